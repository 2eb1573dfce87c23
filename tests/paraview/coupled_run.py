# ParaView (pvpython, under xvfb-run) opens a short coupled run's outputs the way a user does:
#   - OpenDataFile finds a reader for the particles (<prefix>.xdmf) and the machine
#     (<prefix>_geom.xdmf); ParaView's three XDMF readers (Xdmf3ReaderS, Xdmf3ReaderT, the
#     legacy XDMFReader) list the same time steps for both series, equal to the Time values in
#     the files and to the time_s of the particle HDF5 files, with no empty step;
#   - every block at every step has cells (particles: one vertex cell per point), the machine's
#     blocks carry the part names (T and legacy readers; the S reader makes unnamed pieces) and
#     every piece its part index as field data and `part` as cell data;
#   - the side covers span the casing, not a 1 m square;
#   - the ParaView state elevsim writes (<prefix>_paraview.py) loads: spheres by speed, machine
#     by part without the covers, and renders;
#   - a frame rendered with examples/paraview/render_run.py (spheres coloured by speed, machine
#     by part) shows the particles that sit in a bucket's bounds on that bucket's pixels, in a
#     second rendering of the buckets alone from the same camera.
# Usage: pvpython coupled_run.py <elevsim> <source dir> <work dir>
import builtins
import os
import re
import shutil
import subprocess
import sys

elevsim, src, work = sys.argv[1:4]
sys.path.insert(0, os.path.join(src, "examples", "paraview"))

from paraview import simple as pv  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402

import render_run  # noqa: E402

fails = 0


def check(ok, what):
    global fails
    print("%s %s" % ("ok  " if ok else "FAIL", what))
    fails += not ok
    return ok


shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
prefix = os.path.join(work, "run")
rc = subprocess.call([elevsim, "run", os.path.join(src, "examples", "validation-default.yaml"),
                      "--duration-s", "0.45", "--no-plots", "--quiet", "-o", prefix])
if not check(rc == 0, "elevsim run (0.45 s) exits 0"):
    sys.exit(1)
parts_x, geom_x = prefix + ".xdmf", prefix + "_geom.xdmf"


def xml_times(path):
    return [float(v) for v in re.findall(r'<Time Value="([^"]+)"', open(path).read())]


want = xml_times(parts_x)
check(len(want) >= 5, "particle series has %d steps (>= 5)" % len(want))
check(xml_times(geom_x) == want, "geometry Time values == particle Time values (%d)" % len(want))
h5t = []
try:
    import h5py  # not part of ParaView; the check is skipped without it
    for k in range(len(want)):
        with h5py.File("%s_%06d.h5" % (prefix, k), "r") as f:
            h5t.append(float(f.attrs["time_s"][()]))
    check(h5t == want, "particle HDF5 time_s == XDMF Time values")
except ImportError:
    print("note: python h5py absent, HDF5 time_s not compared")


def leaves(o, name="", out=None):
    """(name, dataset) of every leaf of a composite data set."""
    out = [] if out is None else out
    if o is None:
        return out
    if o.IsA("vtkMultiPieceDataSet"):
        for i in range(o.GetNumberOfPieces()):
            leaves(o.GetPiece(i), name, out)
    elif o.IsA("vtkMultiBlockDataSet"):
        for i in range(o.GetNumberOfBlocks()):
            md = o.GetMetaData(i) if o.HasMetaData(i) else None
            leaves(o.GetBlock(i), (md.Get(o.NAME()) if md else "") or "", out)
    else:
        out.append((re.sub(r"\[\d+\]$", "", name), o))
    return out


readers = {
    "Xdmf3ReaderS": lambda f: pv.Xdmf3ReaderS(FileName=[f]),
    "Xdmf3ReaderT": lambda f: pv.Xdmf3ReaderT(FileName=[f]),
    "XDMFReader": lambda f: pv.XDMFReader(FileNames=[f]),
}
for f in (parts_x, geom_x):
    p = pv.OpenDataFile(f)
    check(p is not None, "OpenDataFile(%s) picks %s" % (os.path.basename(f),
                                                          p.GetXMLName() if p else None))
names_seen = {}
for rname, make in readers.items():
    rp, rg = make(parts_x), make(geom_x)
    tp, tg = list(rp.TimestepValues), list(rg.TimestepValues)
    check(tp == want and tg == want, "%s: both series list the %d file times exactly" %
          (rname, len(want)))
    bad_cells = bad_parts = bad_field = 0
    names = set()
    for t in want:
        rp.UpdatePipeline(t)
        rg.UpdatePipeline(t)
        pl = leaves(pv.servermanager.Fetch(rp))
        n = sum(d.GetNumberOfPoints() for _, d in pl)
        c = sum(d.GetNumberOfCells() for _, d in pl)
        bad_parts += not (n > 0 and c == n)
        for name, d in leaves(pv.servermanager.Fetch(rg)):
            bad_cells += d.GetNumberOfCells() == 0
            names.add(name)
            if d.GetPointData().GetArray("tension_N") is None:  # not the belt
                bad_field += (d.GetFieldData().GetArray("part_index") is None or
                              d.GetCellData().GetArray("part") is None)
    check(bad_parts == 0, "%s: particles at every step: points > 0, one cell per point" % rname)
    check(bad_cells == 0, "%s: every machine block at every step has cells" % rname)
    check(bad_field == 0, "%s: every part block has field data part_index and cells `part`"
          % rname)
    names_seen[rname] = names
    pv.Delete(rp)
    pv.Delete(rg)
need = {"cover -y", "cover +y", "boot floor", "hood roof", "feed chute", "head drum", "boot drum",
        "bucket 0", "bucket 17", "belt"}
for rname in ("Xdmf3ReaderT", "XDMFReader"):
    missing = need - names_seen[rname]
    check(not missing, "%s: part names as block names (%d names; missing %s)" %
          (rname, len(names_seen[rname]), sorted(missing)))

# covers at casing size
rg = pv.Xdmf3ReaderT(FileName=[geom_x])
rg.UpdatePipeline(want[-1])
blocks = leaves(pv.servermanager.Fetch(rg))


def union(bs):
    b = [1e30, -1e30] * 3
    for d in bs:
        e = d.GetBounds()
        for k in range(3):
            b[2 * k] = builtins.min(b[2 * k], e[2 * k])
            b[2 * k + 1] = builtins.max(b[2 * k + 1], e[2 * k + 1])
    return b


walls = union([d for n, d in blocks if n in ("boot floor", "hood roof", "shaft divider") or
               n.startswith("up shaft") or n.startswith("down shaft") or n.startswith("hood")])
for cname in ("cover -y", "cover +y"):
    cb = union([d for n, d in blocks if n == cname])
    ok = builtins.all(abs(cb[k] - walls[k]) < 0.02 for k in (0, 1, 4, 5))
    check(ok, "%s spans the casing: x %.3f..%.3f z %.3f..%.3f m (walls x %.3f..%.3f z %.3f..%.3f)"
          % (cname, cb[0], cb[1], cb[4], cb[5], walls[0], walls[1], walls[4], walls[5]))

# a rendered frame: particles in a bucket's bounds are drawn on that bucket
frames = os.path.join(work, "frames")
os.makedirs(frames)
parts, geom, view = render_run.build(prefix, [600, 900])
view.ViewTime = want[-1]
render_run.camera(view, geom)
png = os.path.join(frames, "frame.png")
pv.SaveScreenshot(png, view, ImageResolution=[600, 900])
check(os.path.getsize(png) > 10000, "rendered %s (%d bytes)" % (png, os.path.getsize(png)))

rp = pv.Xdmf3ReaderS(FileName=[parts_x])
rp.UpdatePipeline(want[-1])
pts = []
for _, d in leaves(pv.servermanager.Fetch(rp)):
    pts += [d.GetPoint(i) for i in range(d.GetNumberOfPoints())]
inside = []
for name, d in blocks:
    if not name.startswith("bucket "):
        continue
    b = d.GetBounds()
    inside += [p for p in pts if builtins.all(b[2 * k] <= p[k] <= b[2 * k + 1] for k in range(3))]
check(len(inside) >= 3, "%d particles inside bucket bounds at t = %.4f s" % (len(inside),
                                                                              want[-1]))
# the buckets alone, black on white, unlit, same camera
for s in list(pv.GetSources().values()):
    pv.Hide(s, view)
only = pv.ProgrammableFilter(Input=geom)
only.OutputDataSetType = "Same as Input"
only.Script = render_run.without_covers().replace(
    "(name or '').startswith('cover')", "not (name or '').startswith('bucket')")
od = pv.Show(only, view)
od.ColorArrayName = ["CELLS", ""]
od.AmbientColor = od.DiffuseColor = [0, 0, 0]
od.Ambient, od.Diffuse = 1.0, 0.0
mask = os.path.join(frames, "buckets.png")
pv.SaveScreenshot(mask, view, ImageResolution=[600, 900])
rd = vtkPNGReader()
rd.SetFileName(mask)
rd.Update()
img = rd.GetOutput()
W, H, _ = img.GetDimensions()
ren = view.GetRenderer()
hit = 0
for p in inside:
    ren.SetWorldPoint(p[0], p[1], p[2], 1.0)
    ren.WorldToDisplay()
    x, y, _ = ren.GetDisplayPoint()
    dark = False
    for dx in range(-3, 4):
        for dy in range(-3, 4):
            i, j = int(round(x)) + dx, int(round(y)) + dy
            if 0 <= i < W and 0 <= j < H and img.GetScalarComponentAsDouble(i, j, 0, 0) < 128:
                dark = True
    hit += dark
check(inside and hit >= 0.9 * len(inside),
      "%d of %d in-bucket particles fall on bucket pixels of the rendered frame" %
      (hit, len(inside)))
# the ParaView state elevsim wrote beside the run, loaded as File > Load State runs it
state = prefix + "_paraview.py"
if check(os.path.exists(state), "elevsim run wrote %s" % os.path.basename(state)):
    for s in list(pv.GetSources().values()):
        pv.Delete(s)
    exec(compile(open(state).read(), state, "exec"), {"__file__": state, "__name__": "__state__"})
    sv = pv.GetActiveView()
    sp, mw = pv.FindSource("spheres"), pv.FindSource("machine without covers")
    check(sp is not None and list(pv.GetDisplayProperties(sp, sv).ColorArrayName) ==
          ["POINTS", "speed_m_s"], "state: particles as spheres coloured by speed_m_s")
    check(mw is not None and list(pv.GetDisplayProperties(mw, sv).ColorArrayName) ==
          ["CELLS", "part"], "state: machine coloured by part")
    if mw is not None:
        mw.UpdatePipeline(want[-1])
        nm = {n for n, _ in leaves(pv.servermanager.Fetch(mw))}
        check("bucket 0" in nm and not builtins.any(n.startswith("cover") for n in nm),
              "state: the machine's blocks without the covers (%d blocks: %s, ...)" %
              (len(nm), ", ".join(sorted(nm)[:4])))
    ann = list(pv.GetColorTransferFunction("part").Annotations)
    named = dict(zip(ann[0::2], ann[1::2]))
    check(named.get("0") is None and "bucket 0" in named.values() and len(named) >= 20,
          "state: the part legend names the parts (%d annotations: %s, ...)" %
          (len(named), ", ".join("%s %s" % kv for kv in sorted(named.items())[:3])))
    sv.ViewSize = [400, 600]
    sv.ViewTime = want[-1]
    spng = os.path.join(frames, "state.png")
    pv.SaveScreenshot(spng, sv, ImageResolution=[400, 600])
    check(os.path.getsize(spng) > 10000, "state renders %s (%d bytes)" %
          (spng, os.path.getsize(spng)))
# `pvpython <prefix>_paraview.py --pvsm` saves ParaView's XML state beside it, which loads back
pvsm = prefix + ".pvsm"
if os.path.exists(pvsm):
    os.remove(pvsm)
subprocess.run([shutil.which("pvpython") or "pvpython", state, "--pvsm"], check=False, timeout=240,
               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
if check(os.path.exists(pvsm) and os.path.getsize(pvsm) > 1000,
         "pvpython %s --pvsm wrote %s" % (os.path.basename(state), os.path.basename(pvsm))):
    for s_ in list(pv.GetSources().values()):
        pv.Delete(s_)
    pv.LoadState(pvsm)
    check(pv.FindSource("spheres") is not None and pv.FindSource("machine without covers") is not None,
          "the .pvsm loads back with the spheres and the machine")
print("%d failed" % fails)
sys.stdout.flush()
# leave without tearing down the render window: Debian's pvpython under xvfb aborts there
# (GLXBadContext) after everything has been checked
os._exit(1 if fails else 0)
