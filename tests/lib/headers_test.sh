#!/usr/bin/env bash
# tests/lib/headers_test.sh SOURCE_DIR BUILD_DIR — every public header
# (include/flexode/*.h) compiles alone, first thing in a file, as C11 with
# -Wall -Wextra -pedantic -Werror and as C++11 with the same flags; and a C++
# program linking libflexode through them (extern "C") builds and runs: it
# makes a world and a body, steps it once, and checks the body moved by
# v h exactly (the closed form of one free step).
# Negative control: a header with a missing include must fail the same check.
set -euo pipefail
src=$1 build=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
inc="-I$src/include -I$build/include $(pkg-config --cflags ode gsl)"
n=0
for h in "$src"/include/flexode/*.h; do
  b=$(basename "$h")
  printf '#include "flexode/%s"\nint fx_header_test_anchor;\n' "$b" > "$tmp/c.c"
  cc -std=c11 -Wall -Wextra -pedantic -Werror -fsyntax-only $inc "$tmp/c.c" || { echo "FAIL $b as C11"; exit 1; }
  cp "$tmp/c.c" "$tmp/c.cpp"
  c++ -std=c++11 -Wall -Wextra -pedantic -Werror -fsyntax-only $inc "$tmp/c.cpp" || { echo "FAIL $b as C++11"; exit 1; }
  n=$((n + 1))
done
echo "ok   $n headers alone: C11 and C++11, -Wall -Wextra -pedantic -Werror"

# negative control: the same command rejects a header that needs an include it lacks
mkdir -p "$tmp/neg/flexode"
printf '#ifndef NEG_H\n#define NEG_H\nfx_world *neg(void);\n#endif\n' > "$tmp/neg/flexode/neg.h"
printf '#include "flexode/neg.h"\n' > "$tmp/n.c"
if cc -std=c11 -Wall -Wextra -pedantic -Werror -fsyntax-only -I"$tmp/neg" $inc "$tmp/n.c" 2>/dev/null; then
  echo "FAIL negative control: a header missing world.h compiled"; exit 1
fi
echo "ok   negative control: a header missing an include is rejected"

cat > "$tmp/link.cpp" <<'EOC'
#include <cstdio>
#include <flexode/flexode.h>
int main()
{
    dInitODE2(0);
    fx_world *w = fx_world_create(0.01);
    fx_body_def d = fx_body_def_default();
    d.name = "b";
    d.mass = 2;
    d.inertia[0] = d.inertia[4] = d.inertia[8] = 1;
    d.vel_w[0] = 3;
    fx_err err;
    fx_body *b = fx_world_add_body(w, &d, &err);
    if (!b || fx_world_step(w) != FX_OK) return 1;
    double p[3], o[3] = {0, 0, 0};
    fx_body_point_w(b, o, p);
    std::printf("x after one step %.17g (want 0.03), version %s\n", p[0], FLEXODE_VERSION);
    fx_world_destroy(w);
    dCloseODE();
    return p[0] == 3 * 0.01 ? 0 : 1;
}
EOC
c++ -std=c++11 -Wall -Wextra -pedantic -Werror $inc "$tmp/link.cpp" -o "$tmp/link" -L"$build/flex" -lflexode $(pkg-config --libs ode gsl) -lm
LD_LIBRARY_PATH=$build/flex "$tmp/link" || { echo "FAIL the C++ program"; exit 1; }
echo "ok   a C++ program links libflexode.so and steps a world"
