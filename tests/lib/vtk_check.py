#!/usr/bin/python3
"""tests/lib/vtk_check.py — reads a run's --vtk output back with VTK's own
readers (Debian's python3-vtk9) and checks it against the run's other outputs.

  vtk_check.py tow RUN_DIR      a flexode-tow run (case 2 geometry)
  vtk_check.py sweeper RUN_DIR  a flexode-sweeper run (3-d membrane)

Oracles (every value comes from another output of the same run, or from the
scene's geometry; tolerances are the CSV's 10 significant digits):
- the .pvd lists one time step per row of timeseries.csv, at the same t,
  and each .vtp's TimeValue equals its .pvd time step;
- tow: the debris box's 8 corners average to the bus centre (x, y, z); the
  tether polyline runs from the attachment point to the tug (tug_x..z) and
  carries the CSV's tension; panel 1's strip has 24 stations x 2 rows, its tip
  point's "deflection" equals tip1, and its tip midpoint lies at
  sqrt(0.8^2 + (1 + 5)^2 + tip1^2) m from the bus centre (root (0.8, 1, 0),
  span 5 m along y, bending along z: a rigid rotation keeps the distance);
  after panel 2's break (events.csv) one strip is left and the broken panel
  is one more box among the bodies;
- sweeper: the membrane is nx*ny points and (nx-1)(ny-1) quads; nodes with a
  contact pressure > 0 are the CSV's ncontact; the largest displacement
  along the membrane normal (from the boundary nodes, which sit on the
  frame) is defl_max (1e-6 relative: those nodes follow the frame by a
  linearized rotation).
Negative control: the panel tip check is also run against tip2 at a step
where |tip1 - tip2| is large, and must fail there."""
import csv
import math
import os
import sys
import xml.etree.ElementTree as ET

import vtk


def vtk_to_list(a):
    """A vtkDataArray as a list of floats (1 component) or of tuples."""
    nc = a.GetNumberOfComponents()
    if nc == 1:
        return [a.GetValue(i) for i in range(a.GetNumberOfTuples())]
    return [a.GetTuple(i) for i in range(a.GetNumberOfTuples())]


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]

fails = 0
passes = 0


def check(ok, what):
    global fails, passes
    if ok:
        passes += 1
    else:
        fails += 1
        print("FAIL", what)


def near(got, want, tol, what):
    ok = abs(got - want) <= tol
    check(ok, "%s: got %.12g want %.12g (tol %.3g)" % (what, got, want, tol))
    if ok:
        print("ok   %s: %.6g (tol %.3g)" % (what, got, tol))
    return ok


def tol_of(x):
    return 1e-9 + 2e-9 * abs(x)


def read_series(run):
    pvd = ET.parse(os.path.join(run, "vtk", "flexode.pvd")).getroot()
    steps = {}
    for ds in pvd.iter("DataSet"):
        steps.setdefault(float(ds.get("timestep")), {})[ds.get("name")] = os.path.join(run, "vtk", ds.get("file"))
    return [(t, steps[t]) for t in sorted(steps)]


def read_vtp(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    check(r.GetErrorCode() == 0, "%s: reader error %d" % (path, r.GetErrorCode()))
    return r.GetOutput()


def pts(pd):
    return vtk_to_list(pd.GetPoints().GetData()) if pd.GetNumberOfPoints() else []


def read_csv(run, name):
    with open(os.path.join(run, name)) as f:
        return list(csv.DictReader(f))


def common(run, rows, series, parts):
    near(len(series), len(rows), 0, "time steps in the .pvd = rows of timeseries.csv")
    worst = 0
    for (t, files), row in zip(series, rows):
        worst = max(worst, abs(t - float(row["t"])))
        check(sorted(files) == sorted(parts), "parts at t = %g: %s" % (t, sorted(files)))
    near(worst, 0, 1e-9, "worst |t(.pvd) - t(csv)|")
    t, files = series[len(series) // 2]
    for name, path in files.items():
        tv = read_vtp(path).GetFieldData().GetArray("TimeValue").GetValue(0)
        near(tv, t, 0, "TimeValue of %s" % os.path.basename(path))


def tow(run):
    rows = read_csv(run, "timeseries.csv")
    series = read_series(run)
    common(run, rows, series, ["bodies", "panels", "tethers"])
    breaks = [float(e["t"]) for e in read_csv(run, "events.csv") if e["kind"] == "panel_break"]
    root = (0.8, 1.0, 0.0)
    span = 5.0
    n_tip = 0
    worst_pos = worst_defl = worst_T = worst_c = 0.0
    neg_done = False
    for (t, files), row in zip(series, rows):
        bodies = read_vtp(files["bodies"])
        panels = read_vtp(files["panels"])
        teth = read_vtp(files["tethers"])
        nbroken = sum(1 for b in breaks if b <= t + 1e-12)
        # tug sphere (16 x 9 points) + debris box (8) + one box per broken panel
        check(bodies.GetNumberOfPoints() == 16 * 9 + 8 + 8 * nbroken,
              "bodies at t = %g: %d points (%d broken)" % (t, bodies.GetNumberOfPoints(), nbroken))
        na = bodies.GetFieldData().GetAbstractArray("names")
        names = [na.GetValue(i) for i in range(na.GetNumberOfValues())]
        check(names[:2] == ["debris", "tug"] and len(names) == 2 + nbroken, "body names %s" % names)
        box = pts(bodies)[0:8]  # bodies in world order: debris (a box) first
        c = [sum(p[i] for p in box) / 8 for i in range(3)]
        bus = [float(row[k]) for k in ("x", "y", "z")]
        worst_c = max(worst_c, max(abs(c[i] - bus[i]) for i in range(3)))
        # tether: 2 points (spring), end at the tug, tension of the CSV
        tp = pts(teth)
        tug = [float(row[k]) for k in ("tug_x", "tug_y", "tug_z")]
        check(teth.GetNumberOfLines() == 1, "one tether polyline")
        worst_c = max(worst_c, max(abs(tp[-1][i] - tug[i]) for i in range(3)))
        T = teth.GetCellData().GetArray("tension").GetValue(0)
        worst_T = max(worst_T, abs(T - float(row["tension"])) / (1e-9 + abs(float(row["tension"]))))
        # panels: 2 strips of 24 stations x 2 rows until one breaks
        npan = 2 - nbroken
        check(panels.GetNumberOfPoints() == 48 * npan and panels.GetNumberOfPolys() == 23 * npan,
              "panels at t = %g: %d points, %d quads" % (t, panels.GetNumberOfPoints(), panels.GetNumberOfPolys()))
        if npan == 0:
            continue
        d = panels.GetPointData().GetArray("deflection")
        check(d is not None and d.GetNumberOfComponents() == 1, "deflection point data")
        defl = vtk_to_list(d)
        P = pts(panels)
        # first strip: panel 1 while it is attached (panel 2 breaks first in case 2)
        if breaks and len(breaks) == 2 and t >= breaks[1]:
            continue
        tip_mid = [(P[23][i] + P[24 + 23][i]) / 2 for i in range(3)]
        tip1 = float(row["tip1"])
        worst_defl = max(worst_defl, abs(defl[23] - tip1))
        dist = math.dist(tip_mid, bus)
        want = math.sqrt(root[0] ** 2 + (root[1] + span) ** 2 + tip1 ** 2)
        worst_pos = max(worst_pos, abs(dist - want))
        n_tip += 1
        tip2 = row["tip2"]
        if not neg_done and tip2 not in ("", "nan") and abs(tip1 - float(tip2)) > 2e-3:
            neg_done = True
            bad = math.sqrt(root[0] ** 2 + (root[1] + span) ** 2 + float(tip2) ** 2)
            check(abs(defl[23] - float(tip2)) > 1e-4 and abs(dist - bad) > 1e-7,
                  "negative control: panel 1's tip also matches tip2 at t = %g" % t)
    check(neg_done, "negative control ran (a step with |tip1 - tip2| > 2 mm)")
    check(n_tip > len(rows) // 2, "panel tip compared at %d steps" % n_tip)
    near(worst_c, 0, 2e-8, "worst |debris box centre - (x,y,z)|, |tether end - tug|, m")
    near(worst_defl, 0, 2e-11, "worst |deflection(panel 1 tip) - tip1|, m")
    near(worst_pos, 0, 1e-8, "worst | |tip - bus| - sqrt(0.8^2 + 6^2 + tip1^2) |, m")
    near(worst_T, 0, 1e-8, "worst relative |tension(vtp) - tension(csv)|")
    print("tow: %d steps, %d with panel 1 attached, %d breaks" % (len(series), n_tip, len(breaks)))


def sweeper(run):
    rows = read_csv(run, "timeseries.csv")
    series = read_series(run)
    common(run, rows, series, ["bodies", "membrane"])
    worst_d = 0.0
    contact_steps = 0
    nx = ny = 21
    for (t, files), row in zip(series, rows):
        m = read_vtp(files["membrane"])
        check(m.GetNumberOfPoints() == nx * ny and m.GetNumberOfPolys() == (nx - 1) * (ny - 1),
              "membrane at t = %g: %d points, %d quads" % (t, m.GetNumberOfPoints(), m.GetNumberOfPolys()))
        disp = vtk_to_list(m.GetPointData().GetArray("displacement"))
        pr = vtk_to_list(m.GetPointData().GetArray("contact_pressure"))
        check(len(disp) == nx * ny and len(disp[0]) == 3, "displacement is a 3-vector per point")
        P = pts(m)
        a, b = sub(P[nx - 1], P[0]), sub(P[nx * (ny - 1)], P[0])
        n = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        ln = math.sqrt(sum(x * x for x in n))
        dmax = max(abs(sum(disp[i][k] * n[k] for k in range(3))) / ln for i in range(nx * ny))
        worst_d = max(worst_d, abs(dmax - float(row["defl_max"])) / (1e-9 + abs(float(row["defl_max"]))))
        nc = sum(1 for x in pr if x > 0)
        check(nc == int(float(row["ncontact"])), "t = %g: %d nodes with pressure, ncontact = %s" % (t, nc, row["ncontact"]))
        contact_steps += nc > 0
    check(contact_steps > 0, "some step has contact (else the pressure check is vacuous)")
    # 1e-6: the boundary nodes follow the frame by the step's linearized
    # rotation (flex/membrane.c), so the normal taken from them is off by
    # O((w h)^2) from the frame's own (measured 5.5e-8)
    near(worst_d, 0, 1e-6, "worst relative |max normal displacement - defl_max|")
    print("sweeper: %d steps, %d in contact" % (len(series), contact_steps))


if __name__ == "__main__":
    {"tow": tow, "sweeper": sweeper}[sys.argv[1]](sys.argv[2])
    print("%d passed, %d failed" % (passes, fails))
    sys.exit(1 if fails else 0)
