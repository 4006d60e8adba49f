"""Reads a run's output with VTK's own XML readers (what ParaView uses) and checks it.

Called by tests/run_round_trip.rs as `python vtk_read_back.py OUT_DIR`; prints
`density_sum S` of the last particle snapshot for the test to compare with its own reader.
"""
import glob
import os
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy

out = sys.argv[1]
vtus = sorted(glob.glob(os.path.join(out, "particles_0*.vtu")))
vtps = sorted(glob.glob(os.path.join(out, "walls_0*.vtp")))
assert vtus, "no particle snapshots"
for path in vtus:
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    grid = r.GetOutput()
    n = grid.GetNumberOfPoints()
    assert n > 0, path
    assert grid.GetNumberOfCells() == n, "one vertex cell a particle"
    pd = grid.GetPointData()
    for name, comps in [("id", 1), ("block", 1), ("velocity", 3), ("speed", 1), ("density", 1),
                        ("pressure", 1), ("mass", 1), ("smoothing_length", 1)]:
        a = pd.GetArray(name)
        assert a is not None, f"{path}: no {name}"
        assert a.GetNumberOfComponents() == comps, f"{path}: {name}"
        assert a.GetNumberOfTuples() == n, f"{path}: {name}"
    ids = sorted(vtk_to_numpy(pd.GetArray("id")).tolist())
    assert ids == list(range(n)), f"{path}: ids"
for path in vtps:
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    assert r.GetOutput().GetNumberOfPoints() > 0, path
pvd = glob.glob(os.path.join(out, "*.pvd"))
assert len(pvd) == 1
r = vtk.vtkPVDReader() if hasattr(vtk, "vtkPVDReader") else None
if r is not None:
    r.SetFileName(pvd[0])
    r.UpdateInformation()
last = vtk.vtkXMLUnstructuredGridReader()
last.SetFileName(vtus[-1])
last.Update()
rho = vtk_to_numpy(last.GetOutput().GetPointData().GetArray("density"))
print(f"density_sum {float(rho.sum())!r}")
