# Opens the wear maps written by dem.io.wear_maps_h5_xdmf_cell_fields (fixture) with ParaView
# (pvpython): OpenDataFile must find a reader, and both XDMF readers (vtkXdmfReader for Xdmf2,
# vtkXdmf3Reader) must give one block per part with wear, with the triangle and vertex counts
# the solver wrote and the wear fields as cell arrays, whose sliding_work_J sums to what the
# solver reported (wearmap/expected.txt: part nt nv sum; 1e-12 relative: summation order).
import sys

from paraview.simple import OpenDataFile
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
from vtkmodules.vtkIOXdmf3 import vtkXdmf3Reader

d = sys.argv[1]
xdmf = d + "/run_wear.xdmf"
expected = [line.split() for line in open(d + "/expected.txt")]
fields = ["area_m2", "sliding_work_J", "load_distance_N_m", "normal_impulse_N_s",
          "worn_volume_m3", "worn_depth_m"]
fails = 0
proxy = OpenDataFile(xdmf)
ok = proxy is not None
print("%s ParaView OpenDataFile picks %s" % ("ok  " if ok else "FAIL",
                                           proxy.GetXMLName() if proxy else None))
fails += not ok


def leaves(data, out):
    if data.IsA("vtkMultiBlockDataSet"):
        for k in range(data.GetNumberOfBlocks()):
            b = data.GetBlock(k)
            if b is not None:
                leaves(b, out)
    else:
        out.append(data)
    return out


for name, cls in (("vtkXdmfReader (Xdmf2)", vtkXdmfReader), ("vtkXdmf3Reader", vtkXdmf3Reader)):
    r = cls()
    r.SetFileName(xdmf)
    r.Update()
    blocks = leaves(r.GetOutputDataObject(0), [])
    ok = len(blocks) == len(expected)
    print("%s %s: %d blocks, want %d" % ("ok  " if ok else "FAIL", name, len(blocks),
                                         len(expected)))
    fails += not ok
    for b, e in zip(blocks, expected):
        nt, nv, sw = int(e[1]), int(e[2]), float(e[3])
        cd = b.GetCellData()
        names = [cd.GetArrayName(k) for k in range(cd.GetNumberOfArrays())]
        arr = cd.GetArray("sliding_work_J")
        s = sum(arr.GetValue(k) for k in range(arr.GetNumberOfTuples())) if arr else float("nan")
        ok = (b.GetNumberOfCells() == nt and b.GetNumberOfPoints() == nv
              and all(f in names for f in fields) and abs(s - sw) <= 1e-12 * abs(sw))
        print("%s %s part %s: %d cells (want %d), %d points (want %d), cell arrays %s, "
              "sum sliding_work_J %.17g (want %.17g)" % ("ok  " if ok else "FAIL", name, e[0],
              b.GetNumberOfCells(), nt, b.GetNumberOfPoints(), nv, sorted(names), s, sw))
        fails += not ok
print("%d failed" % fails)
sys.exit(1 if fails else 0)
