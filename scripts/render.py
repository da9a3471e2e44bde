#!/usr/bin/python3
"""Render one frame of each gangue VTK series (.pvd of .vtp files) to PNG, off screen.

usage: scripts/render.py [--frame N] [--out DIR] [--size WxH] PATH...
  PATH: .pvd files, or folders whose *.pvd are all rendered (gangue compress / gangue dem out).
  --frame: index into each series (default -1, the last state; negative counts from the end).
Writes DIR/<series>_<frame>.png (DIR defaults to the .pvd's folder) and prints one line per
image: file, state name, points, cells.

Uses Debian's python3-vtk9 (hence /usr/bin/python3). Without a display, run it under
`xvfb-run -a /usr/bin/python3 scripts/render.py ...`. Particles (point data "radius") are drawn as
spheres of their radius, contacts (cell data "force_N") as lines coloured by force, walls and
other surfaces as translucent grey; the camera looks along +y at the whole scene.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import vtk


def series_files(pvd):
    """(name, .vtp path) of each DataSet of a .pvd, in order."""
    root = ET.parse(pvd).getroot()
    base = os.path.dirname(os.path.abspath(pvd))
    out = []
    for ds in root.iter("DataSet"):
        out.append((ds.get("name") or ds.get("timestep") or "", os.path.join(base, ds.get("file"))))
    if not out:
        raise SystemExit("%s: no DataSet in the collection" % pvd)
    return out


def read_vtp(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0 or r.GetOutput() is None:
        raise SystemExit("%s: VTK cannot read it" % path)
    return r.GetOutput()


def actor_for(poly):
    """Spheres for particles, force-coloured lines for contacts, grey surfaces otherwise."""
    pd, cd = poly.GetPointData(), poly.GetCellData()
    mapper = vtk.vtkPolyDataMapper()
    actor = vtk.vtkActor()
    if pd.GetArray("radius") is not None:
        pd.SetActiveScalars("radius")
        sphere = vtk.vtkSphereSource()
        sphere.SetRadius(1.0)
        sphere.SetThetaResolution(16)
        sphere.SetPhiResolution(12)
        glyph = vtk.vtkGlyph3D()
        glyph.SetInputData(poly)
        glyph.SetSourceConnection(sphere.GetOutputPort())
        glyph.SetScaleModeToScaleByScalar()
        glyph.SetScaleFactor(1.0)
        glyph.SetColorModeToColorByScale()
        mapper.SetInputConnection(glyph.GetOutputPort())
        mapper.ScalarVisibilityOff()
        actor.GetProperty().SetColor(0.80, 0.62, 0.45)
    elif cd.GetArray("force_N") is not None:
        cd.SetActiveScalars("force_N")
        mapper.SetInputData(poly)
        mapper.SetScalarModeToUseCellData()
        lo, hi = cd.GetArray("force_N").GetRange()
        lut = vtk.vtkLookupTable()
        lut.SetHueRange(0.667, 0.0)  # blue (weak) to red (strong)
        lut.Build()
        mapper.SetLookupTable(lut)
        mapper.SetScalarRange(lo, hi if hi > lo else lo + 1)
        actor.GetProperty().SetLineWidth(2.5)
    else:
        mapper.SetInputData(poly)
        mapper.ScalarVisibilityOff()
        actor.GetProperty().SetColor(0.6, 0.6, 0.65)
        actor.GetProperty().SetOpacity(0.25)
    actor.SetMapper(mapper)
    return actor


def render(poly, png, size, title):
    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)
    actor = actor_for(poly)
    ren.AddActor(actor)
    if poly.GetCellData().GetArray("force_N") is not None and poly.GetPointData().GetArray("radius") is None:
        bar = vtk.vtkScalarBarActor()
        bar.SetLookupTable(actor.GetMapper().GetLookupTable())
        bar.SetTitle("contact force [N]")
        bar.GetTitleTextProperty().SetColor(0, 0, 0)
        bar.GetLabelTextProperty().SetColor(0, 0, 0)
        bar.SetNumberOfLabels(5)
        bar.SetWidth(0.08)
        bar.SetHeight(0.5)
        ren.AddActor2D(bar)
    text = vtk.vtkTextActor()
    text.SetInput(title)
    text.GetTextProperty().SetColor(0, 0, 0)
    text.GetTextProperty().SetFontSize(16)
    text.SetDisplayPosition(10, 10)
    ren.AddActor2D(text)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(*size)
    win.AddRenderer(ren)
    cam = ren.GetActiveCamera()
    cam.SetPosition(0, -1, 0)
    cam.SetFocalPoint(0, 0, 0)
    cam.SetViewUp(0, 0, 1)
    ren.ResetCamera()
    win.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.Update()
    w = vtk.vtkPNGWriter()
    w.SetFileName(png)
    w.SetInputConnection(grab.GetOutputPort())
    w.Write()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--frame", type=int, default=-1)
    ap.add_argument("--out", default="")
    ap.add_argument("--size", default="800x800")
    a = ap.parse_args()
    try:
        size = tuple(int(v) for v in a.size.lower().split("x"))
        assert len(size) == 2 and min(size) > 0
    except (ValueError, AssertionError):
        ap.error("--size must be WxH in pixels, e.g. 800x600, got '%s'" % a.size)
    pvds = []
    for p in a.paths:
        if os.path.isdir(p):
            pvds += sorted(os.path.join(p, f) for f in os.listdir(p) if f.endswith(".pvd"))
        elif p.endswith(".pvd") and os.path.isfile(p):
            pvds.append(p)
        else:
            ap.error("%s: not a .pvd file or a folder" % p)
    if not pvds:
        ap.error("no .pvd series in %s" % " ".join(a.paths))
    for pvd in pvds:
        frames = series_files(pvd)
        if not -len(frames) <= a.frame < len(frames):
            raise SystemExit("%s: --frame %d, but the series has %d frames" % (pvd, a.frame, len(frames)))
        k = a.frame % len(frames)
        name, vtp = frames[k]
        poly = read_vtp(vtp)
        out_dir = a.out or os.path.dirname(os.path.abspath(pvd))
        os.makedirs(out_dir, exist_ok=True)
        stem = os.path.splitext(os.path.basename(pvd))[0]
        png = os.path.join(out_dir, "%s_%03d.png" % (stem, k))
        render(poly, png, size, "%s: %s" % (stem, name))
        print("%s\t%s\t%d points\t%d cells" % (png, name, poly.GetNumberOfPoints(), poly.GetNumberOfCells()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
