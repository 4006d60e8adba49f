"""What the book's ParaView pictures share: a white 2D view, the walls as a wireframe, the
time label, and the particles as Point Gaussian plain circles (used by
paraview-screenshot.py and paraview-ranks.py, run with pvpython from this folder's scripts).
"""

from paraview.simple import GetActiveViewOrCreate, Show, Text, XMLPolyDataReader


def white_view(size=(1200, 760)):
    """The render view, white, without the orientation axes."""
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = list(size)
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    return view


def show_particles(source, view, radius):
    """The particles as plain circles of `radius`."""
    shown = Show(source, view)
    shown.SetRepresentationType("Point Gaussian")
    shown.GaussianRadius = radius
    shown.ShaderPreset = "Plain circle"
    return shown


def show_walls_and_label(view, walls_file, label):
    """The walls of `walls_file` as a dark wireframe, and `label` in the upper left corner."""
    walls = Show(XMLPolyDataReader(FileName=[walls_file]), view)
    walls.SetRepresentationType("Wireframe")
    walls.AmbientColor = walls.DiffuseColor = [0.2, 0.2, 0.2]
    walls.LineWidth = 3.0
    text = Show(Text(Text=label), view)
    text.Color = [0.1, 0.1, 0.1]
    text.WindowLocation = "Upper Left Corner"
