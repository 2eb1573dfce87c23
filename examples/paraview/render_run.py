# Render a coupled run (elevsim run) to PNG frames with ParaView's pvpython:
#   xvfb-run -a pvpython examples/paraview/render_run.py PREFIX [--time T | --all] [--out DIR]
#                                                         [--size W H]
# PREFIX is the run's output prefix (`elevsim run ... -o PREFIX`): it reads PREFIX.xdmf
# (particles, drawn as spheres of their radius coloured by speed) and PREFIX_geom.xdmf (the
# machine, coloured by part; the two side covers are left out so that the inside shows) and
# writes DIR/frame_NNNN.png (DIR defaults to PREFIX_frames). --time renders the snapshot
# nearest T, --all every snapshot (a movie: ffmpeg -i DIR/frame_%04d.png run.mp4), the default
# the last one. The camera looks along +y at the whole machine.
# xvfb-run gives pvpython a display; Debian's ParaView crashes with --force-offscreen-rendering.
import argparse
import builtins
import os
import sys

from paraview import simple as pv


def without_covers():
    """ProgrammableFilter script: the geometry's blocks, flattened, without those named 'cover'."""
    return (
        "inp = self.GetInputDataObject(0, 0)\n"
        "out = self.GetOutputDataObject(0)\n"
        "leaves = []\n"
        "def walk(o):\n"
        "    for i in range(o.GetNumberOfBlocks()):\n"
        "        md = o.GetMetaData(i) if o.HasMetaData(i) else None\n"
        "        name = md.Get(o.NAME()) if md else ''\n"
        "        b = o.GetBlock(i)\n"
        "        if b is None or (name or '').startswith('cover'):\n"
        "            continue\n"
        "        if b.IsA('vtkMultiBlockDataSet'):\n"
        "            walk(b)\n"
        "        else:\n"
        "            leaves.append((name, b))\n"
        "walk(inp)\n"
        "for k, (name, b) in enumerate(leaves):\n"
        "    out.SetBlock(k, b)\n"
        "    out.GetMetaData(k).Set(out.NAME(), name)\n")


def build(prefix, size):
    parts = pv.Xdmf3ReaderS(registrationName="particles", FileName=[prefix + ".xdmf"])
    # the T reader keeps the grids of a step as named blocks (the part names); S makes pieces
    geom = pv.Xdmf3ReaderT(registrationName="machine", FileName=[prefix + "_geom.xdmf"])
    view = pv.GetActiveViewOrCreate("RenderView")
    view.ViewSize = list(size)
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    try:  # ParaView >= 5.10 takes the background from the colour palette unless told not to
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass

    speed = pv.Calculator(registrationName="speed", Input=parts)
    speed.ResultArrayName = "speed_m_s"
    speed.Function = "mag(velocity_m_s)"
    glyph = pv.Glyph(registrationName="spheres", Input=speed, GlyphType="Sphere")
    glyph.ScaleArray = ["POINTS", "radius_m"]
    glyph.ScaleFactor = 2.0  # the sphere source has diameter 1: scale by 2 r
    glyph.GlyphMode = "All Points"
    glyph.GlyphType.ThetaResolution = 12
    glyph.GlyphType.PhiResolution = 8
    gd = pv.Show(glyph, view)
    pv.ColorBy(gd, ("POINTS", "speed_m_s"))
    lut = pv.GetColorTransferFunction("speed_m_s")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    lut.RescaleTransferFunction(0.0, 2.0)

    inside = pv.ProgrammableFilter(registrationName="machine without covers", Input=geom)
    inside.OutputDataSetType = "Same as Input"
    inside.Script = without_covers()
    md = pv.Show(inside, view)
    pv.ColorBy(md, ("CELLS", "part"))
    plut = pv.GetColorTransferFunction("part")
    plut.ApplyPreset("Rainbow Uniform", True)
    md.Opacity = 1.0
    return parts, geom, view


def camera(view, geom):
    geom.UpdatePipeline()
    b = geom.GetDataInformation().GetBounds()
    c = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
    view.CameraFocalPoint = c
    view.CameraPosition = [c[0], c[1] - 4 * builtins.max(b[1] - b[0], b[5] - b[4]), c[2]]
    view.CameraViewUp = [0, 0, 1]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.55 * builtins.max(b[5] - b[4], (b[1] - b[0]) * 3 / 4)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("prefix")
    ap.add_argument("--time", type=float)
    ap.add_argument("--all", action="store_true")
    ap.add_argument("--out")
    ap.add_argument("--size", type=int, nargs=2, default=[800, 1000])
    a = ap.parse_args()
    out = a.out or a.prefix + "_frames"
    os.makedirs(out, exist_ok=True)
    parts, geom, view = build(a.prefix, a.size)
    times = list(parts.TimestepValues or [0.0])
    if a.all:
        chosen = times
    elif a.time is not None:
        chosen = [builtins.min(times, key=lambda t: abs(t - a.time))]
    else:
        chosen = [times[-1]]
    for k, t in enumerate(chosen):
        view.ViewTime = t
        if k == 0:
            camera(view, geom)
        path = os.path.join(out, "frame_%04d.png" % k)
        pv.SaveScreenshot(path, view, ImageResolution=list(a.size))
        print("%s (t = %.17g s)" % (path, t))


if __name__ == "__main__":
    main()
    sys.stdout.flush()
    os._exit(0)  # skips the render window's teardown, where Debian's pvpython aborts (GLX)
