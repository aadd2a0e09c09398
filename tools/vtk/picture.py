#!/usr/bin/python3
"""tools/vtk/picture.py — a ParaView-style picture of one step of a --vtk
series, rendered by VTK itself (what a user sees after opening flexode.pvd
in ParaView): bodies grey, panels coloured by "deflection" and warped by it
x SCALE along their normals (ParaView's Warp By Scalar), tethers as tubes
coloured by "tension", the membrane by "contact_pressure".

  tools/vtk/picture.py RUN_DIR/vtk/flexode.pvd TIME OUT.png [SCALE [EYE]]

EYE (x,y,z, e.g. a scene's render.eye): look at the middle of the scene
from that direction instead of VTK's default (along -z); the tow's close-up
on the debris is kept whenever there are panels.

Needs an OpenGL context: Debian's VTK draws through X, so on a machine
without a display run it under xvfb-run (package xvfb)."""
import sys
import xml.etree.ElementTree as ET
import os

import vtk

pvd, t_want, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
scale = float(sys.argv[4]) if len(sys.argv) > 4 else 50.0
eye = [float(x) for x in sys.argv[5].split(",")] if len(sys.argv) > 5 else None
base = os.path.dirname(pvd)
steps = {}
for ds in ET.parse(pvd).getroot().iter("DataSet"):
    steps.setdefault(float(ds.get("timestep")), {})[ds.get("name")] = os.path.join(base, ds.get("file"))
t = min(steps, key=lambda x: abs(x - t_want))
files = steps[t]


keep = []  # the pipeline's objects must outlive this script's statements


def reader(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    keep.append(r)
    return r


ren = vtk.vtkRenderer()
ren.GradientBackgroundOn()
ren.SetBackground(0.32, 0.34, 0.43)   # ParaView's default background
ren.SetBackground2(0.10, 0.10, 0.16)
win = vtk.vtkRenderWindow()
win.SetOffScreenRendering(1)
win.SetSize(960, 600)
win.AddRenderer(ren)


def bar(lut, title, x):
    sb = vtk.vtkScalarBarActor()
    sb.SetLookupTable(lut)
    sb.SetTitle(title)
    sb.SetNumberOfLabels(5)
    sb.SetPosition(x, 0.08)
    sb.SetWidth(0.08)
    sb.SetHeight(0.5)
    sb.GetTitleTextProperty().SetFontSize(14)
    sb.GetLabelTextProperty().SetFontSize(12)
    ren.AddActor2D(sb)


def lut_cool_warm(lo, hi):
    ctf = vtk.vtkColorTransferFunction()   # ParaView's "Cool to Warm"
    ctf.SetColorSpaceToDiverging()
    ctf.AddRGBPoint(lo, 0.23, 0.30, 0.75)
    ctf.AddRGBPoint(hi, 0.71, 0.02, 0.15)
    return ctf


if "bodies" in files:
    m = vtk.vtkPolyDataMapper()
    m.SetInputConnection(reader(files["bodies"]).GetOutputPort())
    m.ScalarVisibilityOff()
    a = vtk.vtkActor()
    a.SetMapper(m)
    a.GetProperty().SetColor(0.85, 0.85, 0.85)
    a.GetProperty().EdgeVisibilityOn()
    a.GetProperty().SetEdgeColor(0.3, 0.3, 0.3)
    ren.AddActor(a)
if "panels" in files:
    r = reader(files["panels"])
    if r.GetOutput().GetNumberOfPoints():
        nrm = vtk.vtkPolyDataNormals()
        nrm.SetInputConnection(r.GetOutputPort())
        nrm.SplittingOff()
        nrm.ConsistencyOff()
        nrm.AutoOrientNormalsOff()
        nrm.ComputePointNormalsOn()
        r.GetOutput().GetPointData().SetActiveScalars("deflection")
        warp = vtk.vtkWarpScalar()
        warp.SetInputConnection(nrm.GetOutputPort())
        warp.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, "deflection")
        warp.SetScaleFactor(scale)
        warp.Update()
        keep.extend([nrm, warp])
        rng = r.GetOutput().GetPointData().GetArray("deflection").GetRange()
        lim = max(abs(rng[0]), abs(rng[1]), 1e-6)
        lut = lut_cool_warm(-lim, lim)
        m = vtk.vtkPolyDataMapper()
        m.SetInputConnection(warp.GetOutputPort())
        m.SetScalarModeToUsePointFieldData()
        m.SelectColorArray("deflection")
        m.SetLookupTable(lut)
        m.SetScalarRange(-lim, lim)
        a = vtk.vtkActor()
        a.SetMapper(m)
        ren.AddActor(a)
        a.GetProperty().SetAmbient(0.1)
        a.GetProperty().SetSpecular(0.0)
        bar(lut, "deflection (m)", 0.90)
if "tethers" in files:
    r = reader(files["tethers"])
    tube = vtk.vtkTubeFilter()
    tube.SetInputConnection(r.GetOutputPort())
    tube.SetRadius(0.08)
    tube.SetNumberOfSides(12)
    keep.append(tube)
    lut = vtk.vtkColorTransferFunction()
    lut.AddRGBPoint(0, 0.2, 0.4, 1.0)
    lut.AddRGBPoint(40, 1.0, 0.2, 0.1)
    m = vtk.vtkPolyDataMapper()
    m.SetInputConnection(tube.GetOutputPort())
    m.SetScalarModeToUseCellFieldData()
    m.SelectColorArray("tension")
    m.SetLookupTable(lut)
    m.SetScalarRange(0, 40)
    a = vtk.vtkActor()
    a.SetMapper(m)
    ren.AddActor(a)
    bar(lut, "tension (N)", 0.80)
if "membrane" in files:
    r = reader(files["membrane"])
    lut = vtk.vtkColorTransferFunction()
    lut.AddRGBPoint(0, 0.9, 0.9, 0.95)
    lut.AddRGBPoint(max(r.GetOutput().GetPointData().GetArray("contact_pressure").GetRange()[1], 1e-9), 1.0, 0.3, 0.1)
    m = vtk.vtkPolyDataMapper()
    m.SetInputConnection(r.GetOutputPort())
    m.SetScalarModeToUsePointFieldData()
    m.SelectColorArray("contact_pressure")
    m.SetLookupTable(lut)
    a = vtk.vtkActor()
    a.SetMapper(m)
    ren.AddActor(a)
    bar(lut, "contact pressure (Pa)", 0.80)

txt = vtk.vtkTextActor()
txt.SetInput("flexode --vtk, t = %.2f s" % t + ("  (panels warped by deflection x%g)" % scale if "panels" in files else ""))
txt.SetPosition(10, 570)
txt.GetTextProperty().SetFontSize(16)
ren.AddActor2D(txt)

ren.ResetCamera()
cam = ren.GetActiveCamera()
if eye and "panels" not in files:
    f = cam.GetFocalPoint()
    d = cam.GetDistance()
    n = sum(x * x for x in eye) ** 0.5
    cam.SetPosition(*[f[k] + d * eye[k] / n for k in range(3)])
    cam.SetViewUp(0, 0, 1)
    ren.ResetCamera()
if "panels" in files:
    # close on the debris: the first body (the bus box)
    # (bodies_*.vtp: corner k of a box is at (+-x, +-y, +-z)/2 by the bits of k,
    # so its axes are P1 - P0, P2 - P0, P4 - P0): look at the panels' faces
    b = reader(files["bodies"]).GetOutput()
    P = [b.GetPoint(i) for i in range(8)]
    c = [sum(p[k] for p in P) / 8 for k in range(3)]

    def unit(i):
        d = [P[i][k] - P[0][k] for k in range(3)]
        n = sum(x * x for x in d) ** 0.5
        return [x / n for x in d]
    xb, yb, zb = unit(1), unit(2), unit(4)
    cam.SetFocalPoint(*[c[k] + 2.0 * xb[k] for k in range(3)])
    cam.SetPosition(*[c[k] + 15 * zb[k] + 17 * xb[k] - 3 * yb[k] for k in range(3)])
    cam.SetViewUp(*yb)
    ren.ResetCameraClippingRange()
win.Render()
w2i = vtk.vtkWindowToImageFilter()
w2i.SetInput(win)
w2i.Update()
png = vtk.vtkPNGWriter()
png.SetFileName(out)
png.SetInputConnection(w2i.GetOutputPort())
png.Write()
print("%s: t = %.4f s" % (out, t))
