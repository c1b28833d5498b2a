"""ParaView's standard view of a rockdem run's VTK output (docs/paraview.md).

Disks are filled circles of their radius, coloured by a point field (the grips grey, as in
rockdem's own frames); contacts are lines coloured by state, the crack (broken and re-closed
contacts) drawn thick; displacements are magnified; a title gives the step, strain and stress
of the shown frame (its field data), a scale bar the size.

Headless (pvbatch needs an X display: Debian's ParaView has no EGL or OSMesa, and aborts with
--force-offscreen-rendering):
  xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch scripts/paraview/rockdem_view.py \\
      RUN/vtk/run.pvd OUT.png [--field axial_stress_pa] [--time last|first|INDEX] \\
      [--magnification M] [--size 1200 900] [--every-frame FOLDER]
(concurrent `xvfb-run -a` can pick the same display, and one then aborts with "bad X server
connection": give each its own start, `xvfb-run -n N -a`). pvpython takes the same arguments.
In the GUI's Python shell (View › Python Shell):
  import sys; sys.path.append("SOURCE/scripts/paraview"); import rockdem_view
  shown = rockdem_view.standard_view("RUN/vtk/run.pvd")
builds the pipeline in the active view at the last frame; the time slider then steps through
the frames (the colour range stays; shown.show_time(t) rescales it to frame t's).

--magnification defaults to the run's preset.json output.magnification (1 without one), so
the picture shows the deformation as rockdem's PNG frames do.
"""
import argparse
import json
import math
import os

import paraview.simple as pv

# Point fields: title, unit, factor from SI, whether signed (a diverging map about zero).
# ASCII and Latin-1 only: ParaView's own fonts have no Greek letters.
FIELDS = {
    "axial_stress_pa": ("axial stress", "MPa", 1e-6, True),
    "displacement_m": ("displacement", "µm", 1e6, False),
    "velocity_m_per_s": ("speed", "mm/s", 1e3, False),
    "rotation_rad": ("rotation", "mrad", 1e3, True),
    "angular_velocity_rad_per_s": ("angular velocity", "rad/s", 1.0, True),
    "damage": ("damage", "", 1.0, False),
    "radius_m": ("radius", "mm", 1e3, False),
}
VECTOR_FIELDS = {"displacement_m", "velocity_m_per_s"}

# Contact states as docs/paraview.md numbers them, in rockdem's renderer's colours (RGB 0..1).
# State 7 (open: created touching, now apart) is not drawn, as in rockdem's frames.
STATES = [
    (0, "elastic", (0.27, 0.27, 0.27)),
    (1, "yielding", (1.0, 0.59, 0.0)),
    (2, "softened to zero", (0.63, 0.24, 0.78)),
    (3, "broken in tension", (0.86, 0.08, 0.12)),
    (4, "broken in shear", (0.08, 0.35, 0.9)),
    (5, "re-closed", (0.08, 0.67, 0.24)),
    (6, "frictional", (0.51, 0.51, 0.51)),
]
GRIP_COLOUR = (0.47, 0.47, 0.51)
INK = (0.12, 0.12, 0.12)

# Layout in pixels: the packing is fitted into the image less these margins (title above,
# scale bar below), beside a column for the colour bar and the contact legend; the two are
# centred together.
MARGIN_TOP, MARGIN_BOTTOM, MARGIN_SIDE, LEGEND_GAP, LEGEND_WIDTH = 60, 70, 30, 70, 250


def open_run(pvd):
    """The PVD reader of a run."""
    return pv.PVDReader(FileName=os.path.abspath(pvd))


def time_steps(reader):
    """The run's time steps (s); one, 0, for a file without time."""
    return list(reader.TimestepValues) or [0.0]


def run_folder(pvd):
    """RUN of RUN/vtk/run.pvd."""
    return os.path.dirname(os.path.dirname(os.path.abspath(pvd)))


def preset(pvd):
    """The run's preset.json, {} without one."""
    try:
        with open(os.path.join(run_folder(pvd), "preset.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def preset_magnification(pvd):
    """output.magnification of the run's preset, 1 without one."""
    return float(preset(pvd).get("output", {}).get("magnification", 1.0))


def run_name(pvd):
    """The preset's name, else the run folder's."""
    return preset(pvd).get("name") or os.path.basename(run_folder(pvd))


def warped(source, magnification):
    """The points moved to initial + magnification × displacement, as rockdem draws them.

    A point already sits at initial + displacement, hence the warp by (magnification − 1).
    """
    if magnification == 1.0:
        return source
    return pv.WarpByVector(Input=source, Vectors=["POINTS", "displacement_m"], ScaleFactor=magnification - 1.0)


def shown_values(source, field):
    """The field in display units as point array 'shown'."""
    _, _, factor, _ = FIELDS[field]
    value = f"mag({field})" if field in VECTOR_FIELDS else field
    return pv.Calculator(Input=source, AttributeType="Point Data", ResultArrayName="shown", Function=f"{factor!r} * {value}")


def disks_of_role(glyphs, low, high):
    """The circles of the disks whose role is within [low, high] (0 free, 1 and 2 the grips)."""
    return pv.Threshold(Input=glyphs, Scalars=["POINTS", "role"], ThresholdMethod="Between",
                        LowerThreshold=low, UpperThreshold=high)


def circles(source, filled):
    """A 2D circle glyph of the disk's diameter at every disk."""
    glyph = pv.Glyph(Input=source, GlyphType="2D Glyph", GlyphMode="All Points", ScaleArray=["POINTS", "radius_m"],
                     ScaleFactor=2.0, OrientationArray=["POINTS", "No orientation array"])
    glyph.GlyphType.GlyphType = "Circle"
    glyph.GlyphType.Filled = int(filled)
    # The proxy does not expose the circle's resolution (8 sides by default); with the built-in
    # server (pvbatch, pvpython, the GUI unconnected) the VTK source is at hand.
    source_2d = glyph.GlyphType.GetClientSideObject()
    if hasattr(source_2d, "SetResolution"):
        source_2d.SetResolution(48)
    return glyph


def contact_states(source, low, high):
    """The contacts whose state is within [low, high]."""
    return pv.Threshold(Input=source, Scalars=["CELLS", "state"], ThresholdMethod="Between",
                        LowerThreshold=low, UpperThreshold=high)


def state_colours():
    """The categorical colour map of contact states."""
    lut = pv.GetColorTransferFunction("state")
    lut.InterpretValuesAsCategories = 1
    lut.Annotations = [str(v) for code, name, _ in STATES for v in (code, name)]
    lut.IndexedColors = [c for _, _, colour in STATES for c in colour]
    return lut


def field_colours(field):
    """The colour map of the disks' field: diverging about zero if signed, else Viridis."""
    _, _, _, signed = FIELDS[field]
    lut = pv.GetColorTransferFunction("shown")
    lut.ApplyPreset("Cool to Warm" if signed else "Viridis (matplotlib)", True)
    lut.AutomaticRescaleRangeMode = "Never"  # StandardView.show_time sets it for each frame
    return lut


def show_lines(source, view, width, depth):
    """Contacts as lines coloured by state, lifted by depth to lie over the disks."""
    display = pv.Show(source, view)
    display.Representation = "Wireframe"
    display.ColorArrayName = ["CELLS", "state"]  # not pv.ColorBy: it rescales the categories
    display.LookupTable = state_colours()
    display.LineWidth = width
    display.Position = [0.0, 0.0, depth]
    display.SetScalarBarVisibility(view, False)
    return display


def style_bar(bar, title, length):
    """A vertical scalar bar in ink on white (StandardView.fit places it)."""
    bar.Title = title
    bar.ComponentTitle = ""
    bar.WindowLocation = "Any Location"
    bar.Orientation = "Vertical"
    bar.ScalarBarLength = length
    bar.TitleColor = bar.LabelColor = list(INK)
    bar.TitleFontSize = 18
    bar.LabelFontSize = 16
    bar.TitleBold = bar.LabelBold = 0
    bar.HorizontalTitle = 1
    bar.TitleJustification = "Left"
    bar.RangeLabelFormat = "%-#.3g"
    bar.Visibility = 1


def show_text(source, view, location, size):
    """A text source's display in ink."""
    display = pv.Show(source, view)
    display.WindowLocation = location
    display.FontSize = size
    display.Color = list(INK)
    display.Justification = "Left"
    return display


def title_expression(name):
    """A Python Annotation expression: name, step, strain and stress of the frame, crack counts."""
    return (f"{name!r} + '  ·  step %d  ·  strain %.3f ‰  ·  stress %.3f MPa\\n"
            "contacts broken in tension %d, in shear %d, re-closed %d' % "
            "(step[0], 1e3 * strain[0], 1e-6 * stress_pa[0], (input.CellData['state'] == 3).sum(), "
            "(input.CellData['state'] == 4).sum(), (input.CellData['state'] == 5).sum())")


class StandardView:
    """The pipeline of the standard view in a render view, and what a frame needs."""

    def __init__(self, reader, field, magnification, view):
        self.view = view
        self.field = field
        self.magnification = magnification
        self.reader = reader
        pv.GetAnimationScene().UpdateAnimationUsingDataTimeSteps()  # the GUI's time slider on the frames
        moved = warped(reader, magnification)
        self.disks = circles(shown_values(moved, field), filled=True)
        self.free = disks_of_role(self.disks, 0, 0)
        x0, x1, y0, y1 = self.packing_bounds(time_steps(reader)[0])
        depth = 1e-3 * max(x1 - x0, y1 - y0)  # layers in front of the disks (the camera looks along −z)

        free = pv.Show(self.free, view)
        free.ColorArrayName = ["POINTS", "shown"]
        free.LookupTable = field_colours(field)
        free.Ambient, free.Diffuse = 1.0, 0.0  # the map's own colours, unshaded
        title, unit, _, _ = FIELDS[field]
        self.colour_bar = pv.GetScalarBar(free.LookupTable, view)
        style_bar(self.colour_bar, f"{title} ({unit})" if unit else title, 0.36)
        grips = pv.Show(disks_of_role(self.disks, 1, 2), view)
        pv.ColorBy(grips, None)
        grips.AmbientColor = grips.DiffuseColor = list(GRIP_COLOUR)

        outlines = pv.Show(circles(moved, filled=False), view)
        pv.ColorBy(outlines, None)
        outlines.AmbientColor = outlines.DiffuseColor = [0.2, 0.2, 0.2]
        outlines.Position = [0.0, 0.0, depth]

        show_lines(contact_states(moved, 0, 6), view, 1.5, 2 * depth)
        crack = show_lines(contact_states(moved, 3, 5), view, 3.0, 3 * depth)
        self.legend = pv.GetScalarBar(crack.LookupTable, view)
        style_bar(self.legend, "contacts", 0.30)
        self.legend.TextPosition = "Ticks left/bottom, annotations right/top"  # names right of the swatches

        show_text(pv.PythonAnnotation(Input=reader, ArrayAssociation="Field Data",
                                      Expression=title_expression(run_name(reader.FileName))), view, "Upper Left Corner", 18)
        self.scale_bar = pv.Line()
        bar = pv.Show(self.scale_bar, view)
        bar.AmbientColor = bar.DiffuseColor = list(INK)
        bar.LineWidth = 4.0
        self.scale_label = pv.Text()
        label = show_text(self.scale_label, view, "Any Location", 16)
        label.TextPropMode = "Billboard 3D Text"  # anchored to the bar's end in world coordinates
        self.scale_label_display = label

        view.InteractionMode = "2D"
        view.CameraParallelProjection = 1
        view.OrientationAxesVisibility = 0
        view.UseColorPaletteForBackground = 0
        view.Background = [1.0, 1.0, 1.0]
        view.UseFXAA = 1  # smooth circle edges and lines

    def packing_bounds(self, time):
        """(x0, x1, y0, y1) of the drawn disks at a time."""
        self.disks.UpdatePipeline(time)
        x0, x1, y0, y1, _, _ = self.disks.GetDataInformation().GetBounds()
        return x0, x1, y0, y1

    def fit(self, times):
        """Camera and scale bar for frames at these times: all of them fit, at one scale."""
        boxes = [self.packing_bounds(t) for t in times]
        x0, x1 = min(b[0] for b in boxes), max(b[1] for b in boxes)
        y0, y1 = min(b[2] for b in boxes), max(b[3] for b in boxes)
        width, height = self.view.ViewSize
        # World per pixel: the packing fills the image less the margins, whichever way is tighter.
        per_px = max((x1 - x0) / (width - 2 * MARGIN_SIDE - LEGEND_WIDTH), (y1 - y0) / (height - MARGIN_TOP - MARGIN_BOTTOM))
        left = 0.5 * (width - (x1 - x0) / per_px - LEGEND_WIDTH)  # the packing's left edge, px
        centre_x = x0 + (0.5 * width - left) * per_px
        centre_y = 0.5 * (y0 + y1) + 0.5 * (MARGIN_BOTTOM - MARGIN_TOP) * per_px
        self.view.CameraFocalPoint = [centre_x, centre_y, 0.0]
        self.view.CameraPosition = [centre_x, centre_y, 10.0 * (x1 - x0 + y1 - y0)]
        self.view.CameraViewUp = [0.0, 1.0, 0.0]
        self.view.CameraParallelScale = 0.5 * height * per_px
        self.place_scale_bar(x0, x1, y0 - 0.5 * MARGIN_BOTTOM * per_px)
        legend_x = (width - left - LEGEND_WIDTH + LEGEND_GAP) / width
        self.colour_bar.Position = [legend_x, 0.52]
        self.legend.Position = [legend_x, 0.10]

    def place_scale_bar(self, x0, x1, y):
        """The largest 1, 2 or 5 × 10^k mm within a quarter of the width, as rockdem's frames."""
        quarter_mm = 0.25 * (x1 - x0) * 1e3
        decade = 10.0 ** math.floor(math.log10(quarter_mm))
        bar_mm = next(m * decade for m in (5, 2, 1) if quarter_mm >= m * decade)
        self.scale_bar.Point1 = [x0, y, 0.0]
        self.scale_bar.Point2 = [x0 + bar_mm * 1e-3, y, 0.0]
        note = f"    displacements × {self.magnification:g}" if self.magnification != 1.0 else ""
        self.scale_label.Text = f"{bar_mm:g} mm{note}"
        self.scale_label_display.BillboardPosition = [x0 + bar_mm * 1e-3 * 1.1, y, 0.0]

    def show_time(self, time):
        """The frame at a time, its colour map rescaled to its values (symmetric if signed)."""
        pv.GetAnimationScene().AnimationTime = time
        self.free.UpdatePipeline(time)
        values = self.free.PointData["shown"]
        low, high = values.GetRange() if values else (0.0, 0.0)  # None: no free disks
        if FIELDS[self.field][3]:
            high = max(abs(low), abs(high)) or 1.0
            low = -high
        elif high <= low:
            high = low + 1.0
        pv.GetColorTransferFunction("shown").RescaleTransferFunction(low, high)


def standard_view(pvd, field="axial_stress_pa", magnification=None, view=None):
    """The standard view of a run in a render view (the active one by default), at its last frame."""
    view = view or pv.GetActiveViewOrCreate("RenderView")
    if magnification is None:
        magnification = preset_magnification(pvd)
    reader = open_run(pvd)
    last = time_steps(reader)[-1]
    shown = StandardView(reader, field, magnification, view)
    pv.Render(view)  # the first pv.Render of a session resets the camera: before fit(), not after
    shown.fit([last])
    shown.show_time(last)
    return shown


def chosen_time(times, choice):
    """--time: last, first or an index into the run's time steps (negative from the end)."""
    if choice in ("last", "first"):
        return times[-1 if choice == "last" else 0]
    try:
        return times[int(choice)]
    except (ValueError, IndexError):
        raise SystemExit(f"--time {choice}: last, first or an index of the {len(times)} time steps")


def save(view, path, size):
    """The view as a PNG of this size."""
    pv.SaveScreenshot(path, view, ImageResolution=list(size), TransparentBackground=0)
    print(f"wrote {path}")


def main():
    parser = argparse.ArgumentParser(description="ParaView's standard view of a rockdem run (docs/paraview.md).")
    parser.add_argument("pvd", help="RUN/vtk/run.pvd")
    parser.add_argument("png", help="the picture to write")
    parser.add_argument("--field", default="axial_stress_pa", choices=sorted(FIELDS), help="disk colour (default %(default)s)")
    parser.add_argument("--time", default="last", help="last (default), first or a time step's index")
    parser.add_argument("--magnification", type=float, help="displacements drawn × this (default: the run's preset's)")
    parser.add_argument("--size", type=int, nargs=2, default=[1200, 900], metavar=("WIDTH", "HEIGHT"))
    parser.add_argument("--every-frame", metavar="FOLDER", help="also write FOLDER/frame_NNNNN.png for every time step")
    args = parser.parse_args()

    view = pv.CreateView("RenderView")
    view.ViewSize = args.size
    reader = open_run(args.pvd)
    times = time_steps(reader)
    time = chosen_time(times, args.time)  # before StandardView: pvbatch crashes leaving by SystemExit after it
    magnification = preset_magnification(args.pvd) if args.magnification is None else args.magnification
    shown = StandardView(reader, args.field, magnification, view)
    shown.fit([time])
    shown.show_time(time)
    save(view, args.png, args.size)
    if args.every_frame:
        os.makedirs(args.every_frame, exist_ok=True)
        shown.fit(times)  # one scale for the whole sequence
        for index, t in enumerate(times):
            shown.show_time(t)
            save(view, os.path.join(args.every_frame, f"frame_{index:05d}.png"), args.size)


if __name__ == "__main__":
    main()
