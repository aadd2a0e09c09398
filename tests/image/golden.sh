# tests/image/golden.sh — the golden frames' settings, in one place: sourced
# by tests/image/image_test.sh (CI) and tools/update-golden.sh (make update-golden).
#
# The tow of case 2 at 320x240, aa 2. The step is pinned so a change of the
# tow's default step does not move the goldens.
GOLDEN_ARGS="--case 2 --size 320x240 --set run.dt=0.002 --set render.aa=2"
# A camera following the debris from behind-left-above, so both panels show
# face-on with their bending (the scene is its own close-up: no inset).
FOLLOW="--set render.camera=follow --set render.follow=debris --set render.eye=-19,-8,7"
# The sweeper from an oblique side, so the membrane's bulge reads (the
# default view is face-on).
SWEEPER="--set render.eye=-25,-30,15 --set render.target=0,0,0"
# name  time (s)  extra arguments. tow_* come from render_tow_shots (the tow's
# world stepped to the instant); sweeper_* from flexode-sweeper --frames at
# 0.1 fps (so the time is a multiple of 10 s), its own text lines included.
GOLDEN_SHOTS="
tow_t0         0      $FOLLOW
tow_deflect    48.24  $FOLLOW
tow_broken     57     $FOLLOW
tow_auto       48.24  --set render.camera=auto
tow_lumped     30     --set render.camera=auto --set tether.model=lumped
sweeper_burn   30     $SWEEPER
"
# tow_t0: t = 0, panels straight, tether slack (dashed). tow_deflect: panel 2
# at -9.9 mm, 20 ms before it breaks. tow_broken: 8.7 s after that break,
# panel 2 adrift, panel 1 bending at -6 mm. tow_auto: the default view of
# --frames (whole tow, close-up of the debris) at the tow_deflect instant.
# tow_lumped: the fidelity scene, the lumped-mass tether's node polyline at
# 30 s. sweeper_burn: the sweeper 30 s in, pushing the debris with the
# membrane bulged 0.59 m, module plumes on.
#
# Measured noise is zero (byte-identical frames across reruns, LP_NUM_THREADS
# 0/1/2, LP_NATIVE_VECTOR_WIDTH 128/256, -O0 vs -O2 builds). The tolerance
# admits 0.05 % of pixels (38 px) off by more than 16 levels and SSIM down to
# 0.999: about a tenth of the weakest negative control (see docs/render.md),
# room for a Mesa update's rounding on a few edges, none for a real change.
GOLDEN_TOL="thresh=16,frac=0.0005,ssim=0.999"
# Negative controls on tow_deflect (must fail the comparison): the follow
# camera's offset moved 5 cm (of 22 m), and the panels drawn 3 cm further
# bent (0.6 mm of real deflection at x50).
NEG_CAMERA="--set render.eye=-19,-7.95,7"
NEG_DEFLECT="--tip-extra 0.03"

# golden_shot NAME -> "time extra-args" (empty when there is no such shot)
golden_shot() {
  echo "$GOLDEN_SHOTS" | awk -v n="$1" '$1 == n { $1 = ""; sub(/^ +/, ""); print; exit }'
}
golden_names() { echo "$GOLDEN_SHOTS" | awk 'NF { print $1 }'; }

# golden_render BIN DIR NAME [extra args...]: renders shot NAME to DIR/NAME.png
golden_render() {
  local bin=$1 dir=$2 n=$3 spec t rest; shift 3
  spec=$(golden_shot "$n")
  [ -n "$spec" ] || { echo "golden: no shot named $n in tests/image/golden.sh" >&2; return 2; }
  t=${spec%% *} rest=${spec#"$t"}
  mkdir -p "$dir"
  case $n in
  sweeper_*)
    local k tmp
    k=$(printf '%06d' $((${t%.*} / 10)))
    tmp=$(mktemp -d)
    # shellcheck disable=SC2086
    "$bin/flexode-sweeper" --quiet --frames --fps 0.1 --duration "$t" --size 320x240 --set render.aa=2 $rest "$@" \
      --out "$tmp" && mv "$tmp/frames/frame_$k.png" "$dir/$n.png"
    local st=$?; rm -rf "$tmp"; return $st ;;
  *)
    # shellcheck disable=SC2086
    "$bin/render_tow_shots" --out "$dir" --shot "$n@$t" $GOLDEN_ARGS $rest "$@" ;;
  esac
}
