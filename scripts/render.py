"""A snapshot of a wetbed run drawn by ParaView off-screen (the paper's Fig. 6, 9, 12): the
particles as spheres coloured by their mixing tag or their bridge count, seen along y.

    xvfb-run -a pvpython scripts/render.py RUN.xdmf -o snap.png
             [--time T] [--color tag|bridges|speed] [--size 400x1000]

RUN.xdmf is the run's particle file (beside its .h5); --time picks the snapshot nearest T
(default the last). Needs Debian's python3-paraview and, for its off-screen window, xvfb
(scripts/deps.sh --viz installs both); Debian's ParaView renders through X.
"""
import argparse

from paraview.simple import (Calculator, ColorBy, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetScalarBar, Glyph, Render, SaveScreenshot, Show, XDMFReader)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("xdmf")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--time", type=float, default=None)
    ap.add_argument("--color", choices=["tag", "bridges", "speed"], default="tag")
    ap.add_argument("--size", default="400x1000")
    a = ap.parse_args()
    reader = XDMFReader(FileNames=[a.xdmf])
    reader.UpdatePipelineInformation()
    times = reader.TimestepValues
    times = list(times) if hasattr(times, "__len__") else [times]
    t = times[-1] if a.time is None else min(times, key=lambda v: abs(v - a.time))
    source = reader
    field = a.color
    if a.color == "speed":
        source = Calculator(Input=reader, ResultArrayName="speed", Function="mag(velocity)")
    glyph = Glyph(Input=source, GlyphType="Sphere", ScaleArray=["POINTS", "radius"], ScaleFactor=2.0,
                  GlyphMode="All Points")
    glyph.GlyphType.ThetaResolution = 8
    glyph.GlyphType.PhiResolution = 6
    width, height = (int(v) for v in a.size.split("x"))
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [width, height]
    view.ViewTime = t
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    shown = Show(glyph, view)
    ColorBy(shown, ("POINTS", field))
    lut = GetColorTransferFunction(field)
    lut.ApplyPreset("Cool to Warm" if field == "tag" else "Viridis (matplotlib)", True)
    shown.SetScalarBarVisibility(view, field != "tag")
    if field != "tag":
        bar = GetScalarBar(lut, view)
        bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    view.CameraPosition = [0.0, -1.0, 0.0]  # along +y, z up, fitted to the particles
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraParallelProjection = 1
    view.ResetCamera()
    Render(view)
    SaveScreenshot(a.out, view, ImageResolution=[width, height])
    print(f"render: {a.xdmf} at t = {t:g} s coloured by {field} -> {a.out}")


if __name__ == "__main__":
    main()
