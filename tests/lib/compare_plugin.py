#!/usr/bin/python3
"""tests/lib/compare_plugin.py A B [--expect-differ]: the example's output
(t, tip1, tip2, tension per line) against flexode's own run of the same
system (plugin_ref). Same rows and times; every value within 1e-12 (absolute
for the tips in m, relative for the tension). Non-vacuous: the tips must
reach 1e-4 m and the tension 1 N. --expect-differ: the negative control (a
run with the thrust scaled by 1 + 1e-6) must differ by more than 1e-12."""
import sys

a = [list(map(float, l.split())) for l in open(sys.argv[1])]
b = [list(map(float, l.split())) for l in open(sys.argv[2])]
differ = "--expect-differ" in sys.argv
ok = len(a) == len(b) and len(a) > 10
worst = [0.0, 0.0, 0.0, 0.0]
for ra, rb in zip(a, b):
    ok = ok and ra[0] == rb[0]
    worst[1] = max(worst[1], abs(ra[1] - rb[1]))
    worst[2] = max(worst[2], abs(ra[2] - rb[2]))
    worst[3] = max(worst[3], abs(ra[3] - rb[3]) / max(1.0, abs(rb[3])))
peak = [max(abs(r[i]) for r in b) for i in range(4)]
print("rows %d/%d; worst |tip1| diff %.3g m, |tip2| %.3g m, tension %.3g rel; peaks tip1 %.4g m, tip2 %.4g m, T %.4g N"
      % (len(a), len(b), worst[1], worst[2], worst[3], peak[1], peak[2], peak[3]))
big = max(worst[1:]) > 1e-12
if differ:
    sys.exit(0 if big else 1)
ok = ok and not big and peak[1] > 1e-4 and peak[2] > 1e-4 and peak[3] > 1
print("ok" if ok else "FAIL")
sys.exit(0 if ok else 1)
