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
where |tip1 - tip2| is large, and must fail there.

  vtk_check.py frame RUN_DIR    a flexode-run scene with a frame body
                                (shape = "frame", no collide: net_catch.cfg)

- frame: the frame body's cells (cell data "body" = its index) are 6 quads
  per bar, 4 bars (a string membrane's frame: 2 posts), on 8 points per bar;
  at t = 0, taken into the body's geometric frame by the pose of the scene's
  keys (run.cfg: pos, rot as a rotation vector; com does not move the shape),
  their bounding box is the frame's outer size from its keys, centred on the
  origin: (L + b) x b x (L + b) for side L and bar section b (flex/membrane.h:
  bars along the square's edges in the x-z plane; a string's two b-cubes at
  x = -L/2, +L/2: (L + b) x b x b), to 1e-9 of L + b; at every step the bars
  are a rigid motion of those at t = 0 (every pairwise distance kept, 1e-9 of
  L + b) whose centroid (the layout is symmetric about the origin) is the
  CSV's geometric origin x, y, z (17 digits: 1e-9 of L + b); every other body
  keeps its shape's count (a cylinder: 32 points, 18 cells) and no vertex is
  left. Negative controls: the t = 0 bounding-box check fails on the can (a
  non-frame body), on the single vertex the writer gave a frame before
  (its geometric origin), and (when rot is not zero) with the pose's
  rotation reversed."""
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


def read_run_cfg(run):
    """run.cfg (flexode-run's scene as run, one key per line) as nested dicts."""
    root = {}
    stack = [root]
    with open(os.path.join(run, "run.cfg")) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            if line.endswith("= {"):
                d = {}
                stack[-1][line[:-3].strip()] = d
                stack.append(d)
            elif line == "};":
                stack.pop()
            else:
                k, v = line.rstrip(";").split("=", 1)
                v = v.strip()
                if v.startswith("["):
                    v = [float(x) for x in v.strip("[]").split(",") if x.strip()]
                elif v.startswith('"'):
                    v = v.strip('"')
                else:
                    v = float(v)
                stack[-1][k.strip()] = v
    return root


def rotvec_matrix(r):
    """Body -> world rotation of a rotation vector (Rodrigues)."""
    a = math.sqrt(sum(x * x for x in r))
    if a == 0:
        return [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    k = [x / a for x in r]
    c, s = math.cos(a), math.sin(a)
    K = [[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]]
    return [[(1 if i == j else 0) * c + s * K[i][j] + (1 - c) * k[i] * k[j] for j in range(3)] for i in range(3)]


def body_cells(pd, idx):
    """The points of the cells whose "body" is idx, and how many cells."""
    body = pd.GetCellData().GetArray("body")
    ids, ncell = set(), 0
    for c in range(pd.GetNumberOfCells()):
        if int(body.GetValue(c)) != idx:
            continue
        ncell += 1
        cell = pd.GetCell(c)
        for k in range(cell.GetNumberOfPoints()):
            ids.add(cell.GetPointId(k))
    P = pts(pd)
    return [P[i] for i in sorted(ids)], ncell


def bbox_in_pose(P, pos, R):
    """Bounding box (lo, hi) of world points P in the frame (pos, R)."""
    g = [[sum(R[k][i] * (p[k] - pos[k]) for k in range(3)) for i in range(3)] for p in P]
    return [min(q[i] for q in g) for i in range(3)], [max(q[i] for q in g) for i in range(3)]


def bbox_err(P, pos, R, size):
    """Largest deviation of the box of P (in the pose) from +-size/2."""
    lo, hi = bbox_in_pose(P, pos, R)
    return max(max(abs(lo[i] + 0.5 * size[i]), abs(hi[i] - 0.5 * size[i])) for i in range(3))


def frame(run):
    cfg = read_run_cfg(run)
    rows = read_csv(run, "timeseries.csv")
    series = read_series(run)
    names = list(cfg["bodies"])
    fname = [n for n in names if cfg["bodies"][n]["shape"] == "frame"][0]
    fb = cfg["bodies"][fname]
    fidx = names.index(fname)
    others = [n for n in names if n != fname]
    check(fb["collide"] == 0 and fb["at"] == "", "the frame has no geoms and an absolute pos")
    string = any(m["frame"] == fname and m["shape"] == "string" for m in cfg["membranes"].values())
    L, b = fb["dims"][0], fb["dims"][1]
    nbars = 2 if string else 4
    # the outer size from the keys: side + bar section along the bars' axes
    size = [L + b, b, b] if string else [L + b, b, L + b]
    tol = 1e-9 * (L + b)
    pos0, R0 = fb["pos"], rotvec_matrix(fb["rot"])
    print("frame %s: %s, L = %g m, b = %g m, outer %s, pos %s, rot %s" % (fname, "string (2 posts)" if string else
          "square (4 bars)", L, b, size, pos0, fb["rot"]))
    common(run, rows, series, ["bodies", "membrane"])
    P0 = None
    worst_rigid = worst_c = 0.0
    for (t, files), row in zip(series, rows):
        pd = read_vtp(files["bodies"])
        P, nc = body_cells(pd, fidx)
        check(nc == 6 * nbars and len(P) == 8 * nbars,
              "frame at t = %g: %d cells (want 6 x %d), %d points (want %d)" % (t, nc, nbars, len(P), 8 * nbars))
        check(pd.GetNumberOfVerts() == 0, "t = %g: %d vertices (want none)" % (t, pd.GetNumberOfVerts()))
        for n in others:
            if cfg["bodies"][n]["shape"] == "cylinder":
                Q, nq = body_cells(pd, names.index(n))
                check(nq == 18 and len(Q) == 32, "%s at t = %g: %d cells, %d points (a cylinder: 18, 32)" % (n, t, nq, len(Q)))
        if not P or (P0 is not None and len(P) != len(P0)):
            continue
        if P0 is None:
            P0 = P
            near(bbox_err(P, pos0, R0, size), 0, tol, "t = %g: frame's box in the keys' pose - outer size %s, m" % (t, size))
            # negative controls: the same check where it must fail
            for n in others:
                Q, _ = body_cells(pd, names.index(n))
                e = bbox_err(Q, pos0, R0, size)
                check(e > 1e3 * tol, "negative control: the %s's box passes the frame check (off by %.3g m)" % (n, e))
                print("ok   negative control: the %s's box is %.3g m off the frame's" % (n, e))
            e = bbox_err([pos0], pos0, R0, size)  # the writer's vertex of before
            check(e > 1e3 * tol, "negative control: a vertex at the origin passes (off by %.3g m)" % e)
            print("ok   negative control: the former vertex is %.3g m off" % e)
            if any(fb["rot"]):
                Rt = [[R0[j][i] for j in range(3)] for i in range(3)]
                e = bbox_err(P, pos0, Rt, size)
                check(e > 1e3 * tol, "negative control: the rotation reversed passes (off by %.3g m)" % e)
                print("ok   negative control: with the rotation reversed the box is %.3g m off" % e)
        for i in range(len(P)):
            for j in range(i + 1, len(P)):
                worst_rigid = max(worst_rigid, abs(math.dist(P[i], P[j]) - math.dist(P0[i], P0[j])))
        c = [sum(p[k] for p in P) / len(P) for k in range(3)]
        o = [float(row["%s.%s" % (fname, k)]) for k in "xyz"]
        worst_c = max(worst_c, max(abs(c[k] - o[k]) for k in range(3)))
    check(P0 is not None, "the frame's bars were found")
    moved = math.dist([float(rows[0]["%s.%s" % (fname, k)]) for k in "xyz"],
                      [float(rows[-1]["%s.%s" % (fname, k)]) for k in "xyz"])
    near(worst_rigid, 0, tol, "worst change of a distance between two frame points from t = 0, m")
    near(worst_c, 0, tol, "worst |centroid of the frame's points - (x, y, z) of the CSV|, m")
    print("frame: %d steps, the origin moved %.3g m" % (len(series), moved))


if __name__ == "__main__":
    {"tow": tow, "sweeper": sweeper, "frame": frame}[sys.argv[1]](sys.argv[2])
    print("%d passed, %d failed" % (passes, fails))
    sys.exit(1 if fails else 0)
