# ParaView opens the discharge speed field written by
# ana.discharge.speed_field_rigid_speed_and_hdf5_round_trip (fixture): both XDMF readers (the
# legacy one and Xdmf3) list the bucket angles as time steps, give cells with speed_m_s, vx_m_s,
# vz_m_s and samples at each, and every cell of the field's CSV (written separately, 6 digits)
# has the same values in the cell of ParaView's grid that contains its (x, z) at its angle.
# Usage: pvpython discharge_field.py <dir with discharge_field_io.xdmf and .csv>
import builtins
import os
import sys

from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
from vtkmodules.vtkIOXdmf3 import vtkXdmf3Reader

d = sys.argv[1]
xdmf = os.path.join(d, "discharge_field_io.xdmf")
rows = [line.strip().split(",") for line in open(os.path.join(d, "discharge_field_io.csv"))][1:]
angles = sorted({float(r[0]) for r in rows})
fails = 0


def check(ok, what):
    global fails
    print("%s %s" % ("ok  " if ok else "FAIL", what))
    fails += not ok


for name, cls in (("vtkXdmfReader (legacy)", vtkXdmfReader), ("vtkXdmf3Reader", vtkXdmf3Reader)):
    r = cls()
    r.SetFileName(xdmf)
    r.UpdateInformation()
    times = list(r.GetOutputInformation(0).Get(SDDP.TIME_STEPS()) or [])
    check(builtins.all(a in times for a in angles) and len(times) >= len(angles),
          "%s: %d angles as time steps (%g .. %g deg)" % (name, len(times), times[0], times[-1]))
    bad = n = 0
    for a in angles:
        r.UpdateTimeStep(a)
        g = r.GetOutputDataObject(0)
        if g.IsA("vtkMultiBlockDataSet"):
            g = g.GetBlock(0)
        cd = g.GetCellData()
        arr = {k: cd.GetArray(k) for k in ("speed_m_s", "vx_m_s", "vz_m_s", "samples")}
        if g.GetNumberOfCells() == 0 or None in arr.values():
            bad += 1
            continue
        for row in rows:
            if float(row[0]) != a:
                continue
            n += 1
            ijk, pc = [0, 0, 0], [0.0, 0.0, 0.0]
            inside = g.ComputeStructuredCoordinates([float(row[1]), 0.0, float(row[2])], ijk, pc)
            c = g.ComputeCellId(ijk) if inside else -1
            if c < 0:
                bad += 1
                continue
            v = [arr[k].GetValue(c) for k in ("speed_m_s", "vx_m_s", "vz_m_s", "samples")]
            want = [float(x) for x in row[3:7]]
            ok = builtins.all(abs(v[k] - want[k]) <= 1e-5 * builtins.max(1.0, abs(want[k]))
                              for k in range(3)) and int(v[3]) == int(want[3])
            bad += not ok
    check(n > 0 and bad == 0, "%s: %d CSV cells found with their speed, vx, vz and samples "
          "(%d mismatches)" % (name, n, bad))
print("%d failed" % fails)
sys.stdout.flush()
os._exit(1 if fails else 0)
