"""The tutorial's ParaView screenshot (docs/src/tutorial.md, section 4), made by ParaView itself.

Run with ParaView's Python under a virtual display, after the tutorial's `sph run`:

    xvfb-run -a pvpython docs/tools/paraview-screenshot.py out/dam-break-2d 10 \
        docs/src/figures/tutorial/paraview-dam-break-2d.png

It opens snapshot N of the output folder (its particles `.vtu` and walls `.vtp`) and applies
the settings the tutorial describes: the particles as Point Gaussian with a radius of half
the spacing (drawn as plain circles), coloured by pressure, the walls as a wireframe, a 2D
camera.
"""

import re
import sys

from paraview.simple import ColorBy, GetColorTransferFunction, GetScalarBar, ResetCamera, SaveScreenshot, XMLUnstructuredGridReader
from paraview_common import show_particles, show_walls_and_label, white_view

folder, frame, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
pvd = open(f"{folder}/dam-break-2d.pvd").read()
time = float(re.findall(r'timestep="([^"]+)" part="0"', pvd)[frame])

view = white_view()

particles = XMLUnstructuredGridReader(FileName=[f"{folder}/particles_{frame:05d}.vtu"])
shown = show_particles(particles, view, 0.0125)
ColorBy(shown, ("POINTS", "pressure"))
shown.RescaleTransferFunctionToDataRange(True, False)
shown.SetScalarBarVisibility(view, True)
bar = GetColorTransferFunction("pressure")
bar.ApplyPreset("Viridis (matplotlib)", True)
legend = GetScalarBar(bar, view)
legend.Title = "pressure"
legend.ComponentTitle = ""
legend.TitleColor = legend.LabelColor = [0.1, 0.1, 0.1]

show_walls_and_label(view, f"{folder}/walls_{frame:05d}.vtp", f"t = {time:.2f}")

view.InteractionMode = "2D"
ResetCamera(view)
SaveScreenshot(out, view, ImageResolution=[1200, 760])
