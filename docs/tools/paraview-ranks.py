"""The distributed page's picture (docs/src/distributed.md, section 6), made by ParaView itself.

Run with ParaView's Python under a virtual display, after a distributed run with `--out`:

    mpirun -np 3 target/release/sph-mpi run crates/sph/scenes/dam-break-2d.toml --out out/db-mpi
    xvfb-run -a pvpython docs/tools/paraview-ranks.py out/db-mpi 10 \
        docs/src/figures/distributed/ranks-dam-break-2d.png

It opens snapshot N's `.pvtu` (every rank's piece) and the walls, and colours the particles
by the rank that owns them: the slabs of cell layers, and the particles that have drifted out
of theirs since the last re-sort.
"""

import re
import sys

from paraview.simple import (ColorBy, GetColorTransferFunction, GetScalarBar, ResetCamera, SaveScreenshot,
                             XMLPartitionedUnstructuredGridReader)
from paraview_common import show_particles, show_walls_and_label, white_view

folder, frame, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
pvd = open(f"{folder}/dam-break-2d.pvd").read()
time = float(re.findall(r'timestep="([^"]+)" part="0"', pvd)[frame])

view = white_view()

particles = XMLPartitionedUnstructuredGridReader(FileName=[f"{folder}/particles_{frame:05d}.pvtu"])
shown = show_particles(particles, view, 0.0125)
ColorBy(shown, ("POINTS", "rank"))
ranks = GetColorTransferFunction("rank")
ranks.ApplyPreset("Jet", True)
ranks.Discretize = 1
ranks.NumberOfTableValues = 3
ranks.RescaleTransferFunction(-0.5, 2.5)
shown.SetScalarBarVisibility(view, True)
legend = GetScalarBar(ranks, view)
legend.Title = "rank"
legend.ComponentTitle = ""
legend.AddRangeLabels = 0
legend.LabelFormat = "%.0f"
legend.UseCustomLabels = 1
legend.CustomLabels = [0, 1, 2]
legend.TitleColor = legend.LabelColor = [0.1, 0.1, 0.1]

show_walls_and_label(view, f"{folder}/walls_{frame:05d}.vtp", f"t = {time:.2f}, 3 ranks")

view.InteractionMode = "2D"
ResetCamera(view)
SaveScreenshot(out, view, ImageResolution=[1200, 760])
