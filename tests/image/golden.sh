# tests/image/golden.sh — the golden frames' settings, in one place: sourced
# by tests/image/image_test.sh (CI) and tools/update-golden.sh (make update-golden).
#
# The tow of case 2 at 320x240, aa 2. The step is pinned so a change of the
# tow's default step does not move the goldens.
GOLDEN_ARGS="--case 2 --size 320x240 --set run.dt=0.002 --set render.aa=2"
# A camera following the debris from behind-left-above, so both panels show
# face-on with their bending (the scene is its own close-up: no inset).
FOLLOW="--set render.camera=follow --set render.follow=debris --set render.eye=-19,-8,7"
# name  time (s)  extra arguments
GOLDEN_SHOTS="
tow_t0       0      $FOLLOW
tow_deflect  48.24  $FOLLOW
tow_broken   57     $FOLLOW
tow_auto     48.24  --set render.camera=auto
"
# tow_t0: t = 0, panels straight, tether slack (dashed). tow_deflect: panel 2
# at -9.9 mm, 20 ms before it breaks. tow_broken: 8.7 s after that break,
# panel 2 adrift, panel 1 bending at -6 mm. tow_auto: the default view of
# --frames (whole tow, close-up of the debris) at the tow_deflect instant.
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
