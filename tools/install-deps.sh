#!/usr/bin/env bash
# Installs the Debian 12 packages flexode needs (see README "Dependencies").
# Idempotent: when everything is present it only runs dpkg-query and exits (< 1 s).
# Set FLEXODE_NO_INSTALL=1 to skip (e.g. on a machine without root).
set -euo pipefail

PKGS=(
  build-essential cmake pkg-config
  libode-dev libccd-dev            # rigid bodies, contacts (ODE 0.16 double + libccd)
  libconfig-dev                    # scenario files, run.cfg
  libcjson-dev                     # summary.json
  libgsl-dev                       # root finding, reference integrators, FFT
  libcairo2-dev                    # plots
  libosmesa6-dev libglu1-mesa-dev  # offscreen OpenGL renderer
  libpng-dev                       # PNG frames
  libfreetype-dev fonts-dejavu-core # on-frame text
  libwebp-dev                      # --video without ffmpeg: an animated WebP movie
  python3-vtk9                     # the --vtk test reads the files back with VTK's own readers
  help2man                         # man pages from --help at install
  slurm-wlm munge                  # flexode-sweep --slurm and its single-node cluster test
  jq                               # sweep tests read summary.json
  clang libclang-rt-14-dev         # make test-fuzz: libFuzzer harnesses (tests/fuzz), ASan/UBSan runtimes
)
OPTIONAL=(ffmpeg)                  # video assembly; runs work without it

[ "${FLEXODE_NO_INSTALL:-0}" = 1 ] && exit 0

missing=()
for p in "${PKGS[@]}" ${FLEXODE_WITH_OPTIONAL:+"${OPTIONAL[@]}"}; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
