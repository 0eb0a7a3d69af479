"""Render one frame of an ispher particle series to a PNG with ParaView (the recipe of docs/paraview.md).

    pvpython tools/render_frame.py OUT/particles.xdmf docs/img/dam_break.png [--time T]

Fluid particles (kind 0) as points coloured by pressure, wall and dummy particles
(kind 1, 2) in grey; the frame nearest ``--time`` (default: the last one).
"""
import argparse

from paraview.simple import (
    ColorBy, GetActiveViewOrCreate, GetColorTransferFunction, GetScalarBar, OpenDataFile, SaveScreenshot, Show,
    Threshold,
)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("series", help="particles.xdmf or particles.pvd of a run")
    ap.add_argument("png", help="output image")
    ap.add_argument("--time", type=float, default=None, help="simulated time of the frame (s)")
    ap.add_argument("--size", type=int, nargs=2, default=[1400, 700], metavar=("W", "H"))
    args = ap.parse_args()

    reader = OpenDataFile(args.series)
    times = list(reader.TimestepValues)
    t = times[-1] if args.time is None else min(times, key=lambda s: abs(s - args.time))
    view = GetActiveViewOrCreate("RenderView")
    view.ViewTime = t
    view.ViewSize = args.size
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    try:  # ParaView >= 5.10 uses a palette unless told otherwise
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass

    def kinds(lo, hi):
        th = Threshold(Input=reader, Scalars=["POINTS", "kind"])
        try:  # ParaView >= 5.10
            th.LowerThreshold, th.UpperThreshold = lo, hi
        except AttributeError:
            th.ThresholdRange = [lo, hi]
        return th

    fluid_only = kinds(0, 0)
    fluid = Show(fluid_only, view)
    fluid.SetRepresentationType("Points")
    fluid.PointSize = 6
    ColorBy(fluid, ("POINTS", "pressure"))
    lut = GetColorTransferFunction("pressure")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    fluid.RescaleTransferFunctionToDataRange(False, True)
    fluid.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = "pressure (Pa)"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Upper Center"

    walls = Show(kinds(1, 2), view)
    walls.SetRepresentationType("Points")
    walls.PointSize = 3
    ColorBy(walls, None)
    walls.AmbientColor = walls.DiffuseColor = [0.55, 0.55, 0.55]

    # frame the walls' width and the fluid's height (a tall tank would leave the image empty)
    everything = reader.GetDataInformation().GetBounds()
    fluid_only.UpdatePipeline(t)
    wet = fluid_only.GetDataInformation().GetBounds()
    x0, x1 = everything[0], everything[1]
    y0, y1 = everything[2], min(everything[3], wet[3] + 0.3 * (x1 - x0))
    view.InteractionMode = "2D"
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = [0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0]
    view.CameraPosition = [0.5 * (x0 + x1), 0.5 * (y0 + y1), 10.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    aspect = args.size[0] / args.size[1]
    view.CameraParallelScale = 0.5 * max(y1 - y0, 1.08 * (x1 - x0) / aspect)
    SaveScreenshot(args.png, view, ImageResolution=args.size)
    print(f"{args.png}: frame at t = {t:.4f} s of {args.series}")


if __name__ == "__main__":
    main()
