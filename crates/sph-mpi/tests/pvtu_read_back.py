"""Reads a distributed run's parallel VTK with VTK's own readers (what ParaView uses).

Called by tests/ranks.rs as `python pvtu_read_back.py OUT_DIR RANKS`; every `.pvtu` must
assemble all its pieces (every particle once, from every rank), and the `.pvd` must list
every `.pvtu` and the walls beside each. Prints `points N density_sum S` of the last snapshot.
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

out, ranks = sys.argv[1], int(sys.argv[2])
pvtus = sorted(glob.glob(os.path.join(out, "particles_*.pvtu")))
assert pvtus, "no parallel snapshots"
for path in pvtus:
    r = vtk.vtkXMLPUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    assert r.GetNumberOfPieces() == ranks, f"{path}: {r.GetNumberOfPieces()} pieces"
    grid = r.GetOutput()
    n = grid.GetNumberOfPoints()
    pd = grid.GetPointData()
    for name, comps in [("id", 1), ("rank", 1), ("velocity", 3), ("speed", 1), ("density", 1),
                        ("pressure", 1), ("mass", 1)]:
        a = pd.GetArray(name)
        assert a is not None, f"{path}: no {name}"
        assert a.GetNumberOfComponents() == comps and a.GetNumberOfTuples() == n, f"{path}: {name}"
    ids = sorted(vtk_to_numpy(pd.GetArray("id")).tolist())
    assert ids == list(range(n)), f"{path}: every particle once"
    assert sorted(set(vtk_to_numpy(pd.GetArray("rank")).tolist())) == list(range(ranks)), f"{path}: ranks"
pvd = glob.glob(os.path.join(out, "*.pvd"))
assert len(pvd) == 1
sets = list(ET.parse(pvd[0]).getroot().iter("DataSet"))
listed = [d.get("file") for d in sets if d.get("part") == "0"]
assert listed == [os.path.basename(p) for p in pvtus], listed
# The walls (part 1) at every output time, read by VTK's PolyData reader.
walls = [d.get("file") for d in sets if d.get("part") == "1"]
assert len(walls) == len(pvtus), walls
for w in walls:
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(out, w))
    r.Update()
    assert r.GetOutput().GetNumberOfPoints() > 0, w
print(f"points {n} density_sum {vtk_to_numpy(pd.GetArray('density')).sum():.17e}")
