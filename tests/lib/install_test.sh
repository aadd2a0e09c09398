#!/usr/bin/env bash
# tests/lib/install_test.sh BUILD_DIR SOURCE_DIR PLUGIN_REF PYTHON — the
# installed package, as a user outside the tree sees it (label install):
#   1. cmake --install BUILD_DIR --prefix P (a temporary prefix): the files
#      are there, libflexode.so has SONAME libflexode.so.0;
#   2. examples/ode_plugin/main.c built with `pkg-config --cflags --libs
#      flexode` only, and again by a tiny CMake project with
#      find_package(flexode); both run;
#   3. their outputs (tip deflections, tension every 0.1 s over 20 s) equal
#      those of the same system run by the installed flexode-run
#      (examples/ode_plugin/system.cfg, its timeseries.csv) and by plugin_ref
#      (the same system built in C on flexode's own fx_world loop), to 1e-12
#      (tests/lib/compare_plugin.py; measured: equal to the last bit);
#   4. one version everywhere: --version, pkg-config --modversion,
#      FLEXODE_VERSION from the installed header, the CMake package version;
#   5. the installed flexode-tow runs; man pages; bash completion of a key.
set -euo pipefail
build=$1 src=$2 ref=$3 py=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
P=$tmp/prefix
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$build" --prefix "$P" > "$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "cmake --install"; }
for f in lib/libflexode.so lib/libflexode.so.0 lib/libflexode.a lib/pkgconfig/flexode.pc \
         lib/cmake/flexode/flexodeConfig.cmake lib/cmake/flexode/flexodeConfigVersion.cmake \
         include/flexode/flexode.h include/flexode/version.h include/flexode/world.h include/flexode/flex.h \
         bin/flexode-tow bin/flexode-sweeper share/man/man1/flexode-tow.1 \
         share/bash-completion/completions/flexode-tow share/flexode/sweeps/tow_safety_map.cfg; do
  [ -e "$P/$f" ] || fail "$f not installed"
done
readelf -d "$P/lib/libflexode.so" | grep 'SONAME.*\[libflexode.so.0\]' > /dev/null || fail "SONAME is not libflexode.so.0"
echo "ok   installed: $(cd "$P" && find . -type f | wc -l) files"

# 2. pkg-config only, outside the tree
mkdir "$tmp/pc" && cp "$src/examples/ode_plugin/main.c" "$tmp/pc/"
export PKG_CONFIG_PATH=$P/lib/pkgconfig
(cd "$tmp/pc" && cc -std=c11 -Wall -Wextra -o ode_plugin main.c $(pkg-config --cflags --libs flexode)) || fail "build with pkg-config"
LD_LIBRARY_PATH=$P/lib "$tmp/pc/ode_plugin" 20 > "$tmp/pc.txt" || fail "run the pkg-config build"
LD_LIBRARY_PATH=$P/lib ldd "$tmp/pc/ode_plugin" | grep "$P/lib/libflexode.so.0" > /dev/null || fail "the pkg-config build does not use the installed libflexode.so.0"
echo "ok   pkg-config build: cc main.c $(pkg-config --cflags --libs flexode)"

# ... and find_package(flexode)
mkdir "$tmp/cm" && cp "$src/examples/ode_plugin/main.c" "$tmp/cm/"
cat > "$tmp/cm/CMakeLists.txt" <<'EOC'
cmake_minimum_required(VERSION 3.18)
project(ode_plugin C)
find_package(flexode 0.1 REQUIRED)
add_executable(ode_plugin main.c)
target_link_libraries(ode_plugin PRIVATE flexode::flexode)
file(WRITE ${CMAKE_BINARY_DIR}/version.txt ${flexode_VERSION})
EOC
cmake -S "$tmp/cm" -B "$tmp/cm/build" -DCMAKE_PREFIX_PATH="$P" > "$tmp/cm.log" 2>&1 || { cat "$tmp/cm.log"; fail "configure with find_package"; }
cmake --build "$tmp/cm/build" > "$tmp/cmb.log" 2>&1 || { cat "$tmp/cmb.log"; fail "build with find_package"; }
"$tmp/cm/build/ode_plugin" 20 > "$tmp/cm.txt" || fail "run the find_package build"
echo "ok   find_package(flexode) build"

# 3. equal to flexode's own loop on the same system: flexode-run on the scene, and plugin_ref
"$P/bin/flexode-run" "$src/examples/ode_plugin/system.cfg" --quiet --out "$tmp/run" || fail "flexode-run system.cfg"
[ "$(head -1 "$tmp/run/timeseries.csv")" = "t,tip1,tip2,tension" ] || fail "flexode-run columns"
tail -n +2 "$tmp/run/timeseries.csv" | tr , ' ' > "$tmp/run.txt"
"$py" "$src/tests/lib/compare_plugin.py" "$tmp/pc.txt" "$tmp/run.txt" || fail "pkg-config build differs from flexode-run"
"$py" "$src/tests/lib/compare_plugin.py" "$tmp/cm.txt" "$tmp/run.txt" || fail "find_package build differs from flexode-run"
"$ref" 20 > "$tmp/ref.txt"
"$py" "$src/tests/lib/compare_plugin.py" "$tmp/pc.txt" "$tmp/ref.txt" || fail "pkg-config build differs from flexode's own loop"
"$py" "$src/tests/lib/compare_plugin.py" "$tmp/cm.txt" "$tmp/ref.txt" || fail "find_package build differs from flexode's own loop"
cmp -s "$tmp/pc.txt" "$tmp/ref.txt" && echo "ok   identical bytes"

# 4. one version
v_exe=$("$P/bin/flexode-tow" --version | awk '{print $2}')
v_pc=$(pkg-config --modversion flexode)
v_cm=$(cat "$tmp/cm/build/version.txt")
printf '#include <stdio.h>\n#include <flexode/flexode.h>\nint main(void){puts(FLEXODE_VERSION);return 0;}\n' > "$tmp/v.c"
cc -std=c11 -o "$tmp/v" "$tmp/v.c" $(pkg-config --cflags flexode)
v_h=$("$tmp/v")
[ -n "$v_exe" ] && [ "$v_exe" = "$v_pc" ] && [ "$v_pc" = "$v_h" ] && [ "$v_h" = "$v_cm" ] ||
  fail "versions differ: --version $v_exe, .pc $v_pc, header $v_h, CMake $v_cm"
echo "ok   version $v_h everywhere"

# 5. the installed executables, man page, completion
"$P/bin/flexode-tow" --case 2 --duration 1 --quiet --out "$tmp/tow" || fail "installed flexode-tow"
[ -s "$tmp/tow/summary.json" ] || fail "installed flexode-tow wrote no summary"
[ -f "$P/share/flexode/scenes/tow_case2.cfg" ] || fail "scenes not installed"
grep -q '^\.TH "\?FLEXODE-TOW' "$P/share/man/man1/flexode-tow.1" || fail "man page header"
got=$(bash -c "source '$P/share/bash-completion/completions/flexode-tow'; COMP_WORDS=(flexode-tow --set tether.c); COMP_CWORD=2; _flexode_tow; echo \${COMPREPLY[*]}")
[ "$got" = "tether.ct=" ] || fail "completion of '--set tether.c' gave '$got'"
got=$(bash -c "source '$P/share/bash-completion/completions/flexode-tow'; COMP_WORDS=(flexode-tow --vt); COMP_CWORD=1; _flexode_tow; echo \${COMPREPLY[*]}")
[ "$got" = "--vtk" ] || fail "completion of '--vt' gave '$got'"
echo "ok   installed flexode-tow runs; man page; completion"
echo "install test passed"
