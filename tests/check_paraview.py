"""ctest: ParaView's standard view (scripts/paraview/rockdem_view.py) of a run, rendered headless.

Runs the view script with pvbatch under xvfb-run (Debian's ParaView renders offscreen only with
an X display) on RUN/vtk/run.pvd, its last time step and --every-frame, and checks: exit status
0; the PNG of the requested size; not blank (many colours, a sensible fraction of non-white
pixels); the packing shown: the bounding box of the large blobs of non-white pixels has the
aspect ratio of the drawn disks' bounding box (the last frame's disks, displacements magnified as
the view's default, the preset's output.magnification) and is mostly covered; one PNG per time
step of run.pvd, each of the requested size.

Usage: /usr/bin/python3 check_paraview.py RUN_FOLDER OUT_FOLDER
"""
import collections
import json
import os
import shutil
import struct
import subprocess
import sys
import time
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy
import vtk
from vtk.util.numpy_support import vtk_to_numpy

SIZE = (1200, 900)
TIMEOUT_S = 600
BLOCK = 4  # px: blobs are found on a grid of BLOCK × BLOCK cells, which also bridges hairline gaps

# What a proper picture measures: the Kimachi traction preset's last frame 0.25 of the image
# non-white, the packing's box 0.87 covered, 3,300 colours; an 8 × 16 lattice 0.23, 0.79, 1,700.
MIN_COLOURS = 200
INK_FRACTION = (0.05, 0.7)
MIN_COVER = 0.6
ASPECT_TOLERANCE = 0.05


def fail(message):
    print(f"check_paraview: FAILED: {message}", file=sys.stderr)
    sys.exit(1)


def png_size(path):
    """(width, height) from a PNG's IHDR chunk."""
    with open(path, "rb") as f:
        header = f.read(24)
    if header[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path} is not a PNG")
    return struct.unpack(">II", header[16:24])


def read_png(path):
    """The image as a (height, width, 3) uint8 array (rows bottom-up, as VTK reads them)."""
    reader = vtk.vtkPNGReader()
    reader.SetFileName(str(path))
    reader.Update()
    image = reader.GetOutput()
    width, height, _ = image.GetDimensions()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars())
    return pixels.reshape(height, width, -1)[:, :, :3]


def packing_box(vtp, magnification):
    """(width, height) in m of the disks as drawn: at initial + magnification × displacement."""
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(vtp))
    reader.Update()
    data = reader.GetOutput()
    centres = vtk_to_numpy(data.GetPoints().GetData())[:, :2]
    displacement = vtk_to_numpy(data.GetPointData().GetArray("displacement_m"))[:, :2]
    radius = vtk_to_numpy(data.GetPointData().GetArray("radius_m"))
    drawn = centres + (magnification - 1.0) * displacement  # a point sits at initial + displacement
    low = (drawn - radius[:, None]).min(axis=0)
    high = (drawn + radius[:, None]).max(axis=0)
    return high - low


def blobs(mask):
    """Labels of the 4-connected blobs of a boolean grid and each blob's size (label 0: none)."""
    labels = numpy.zeros(mask.shape, dtype=numpy.int32)
    sizes = [0]
    rows, columns = mask.shape
    for start in zip(*numpy.nonzero(mask)):
        if labels[start]:
            continue
        label = len(sizes)
        labels[start] = label
        queue, size = collections.deque([start]), 0
        while queue:
            r, c = queue.popleft()
            size += 1
            for n in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
                if 0 <= n[0] < rows and 0 <= n[1] < columns and mask[n] and not labels[n]:
                    labels[n] = label
                    queue.append(n)
        sizes.append(size)
    return labels, sizes


def packing_pixels(ink):
    """The ink of the packing: the blobs at least a tenth of the largest (the crack may split
    it; the title, scale bar and colour bars are far smaller)."""
    rows, columns = ink.shape[0] // BLOCK, ink.shape[1] // BLOCK
    cells = ink[:rows * BLOCK, :columns * BLOCK].reshape(rows, BLOCK, columns, BLOCK).any(axis=(1, 3))
    labels, sizes = blobs(cells)
    if len(sizes) == 1:
        fail("no ink in the picture")
    large = [k for k, size in enumerate(sizes) if k and size >= 0.1 * max(sizes)]
    keep = numpy.isin(labels, large).repeat(BLOCK, axis=0).repeat(BLOCK, axis=1)
    return ink[:rows * BLOCK, :columns * BLOCK] & keep


def check_picture(path, expected_aspect):
    width, height = png_size(path)
    if (width, height) != SIZE:
        fail(f"{path} is {width}×{height}, asked for {SIZE[0]}×{SIZE[1]}")
    pixels = read_png(path)
    colours = len(numpy.unique(pixels.reshape(-1, 3), axis=0))
    ink = (pixels < 235).any(axis=2)  # not the white background (anti-aliased edges count)
    ink_fraction = ink.mean()
    print(f"picture {width}×{height}: {colours} colours, non-white fraction {ink_fraction:.3f}")
    if colours < MIN_COLOURS:
        fail(f"{path} has {colours} colours, expected at least {MIN_COLOURS}: blank or flat")
    if not INK_FRACTION[0] <= ink_fraction <= INK_FRACTION[1]:
        fail(f"{path}: non-white fraction {ink_fraction:.3f} outside {INK_FRACTION}")

    packing = packing_pixels(ink)
    rows, columns = numpy.nonzero(packing)
    box_width, box_height = columns.max() - columns.min() + 1, rows.max() - rows.min() + 1
    cover = packing[rows.min():rows.max() + 1, columns.min():columns.max() + 1].mean()
    aspect = box_width / box_height
    print(f"packing in the picture: {box_width}×{box_height} px ({box_width * box_height / (width * height):.3f} of it), "
          f"aspect {aspect:.4f} (the disks' {expected_aspect:.4f}, {aspect / expected_aspect - 1:+.2%}), covered {cover:.3f}")
    if abs(aspect / expected_aspect - 1.0) > ASPECT_TOLERANCE:
        fail(f"{path}: the packing's aspect ratio {aspect:.4f} differs from the disks' {expected_aspect:.4f} "
             f"by more than {ASPECT_TOLERANCE:.0%}")
    if cover < MIN_COVER:
        fail(f"{path}: the packing covers {cover:.3f} of its box, expected at least {MIN_COVER}")
    if box_width < 0.25 * width and box_height < 0.5 * height:
        fail(f"{path}: the packing is {box_width}×{box_height} px, too small a part of the picture")


def main():
    if len(sys.argv) != 3:
        fail("usage: check_paraview.py RUN_FOLDER OUT_FOLDER")
    run, out = Path(sys.argv[1]), Path(sys.argv[2])
    script = Path(__file__).resolve().parents[1] / "scripts" / "paraview" / "rockdem_view.py"
    for tool in ("xvfb-run", "xauth", "pvbatch"):
        if shutil.which(tool) is None:
            fail(f"needs {tool}: apt-get install -y paraview xvfb xauth")
    pvd = run / "vtk" / "run.pvd"
    entries = [d.get("file") for d in ElementTree.parse(pvd).getroot().iter("DataSet")]
    if not entries:
        fail(f"{pvd} lists no time steps")

    picture, frames = out / "paraview-last.png", out / "paraview-frames"
    shutil.rmtree(frames, ignore_errors=True)
    out.mkdir(parents=True, exist_ok=True)
    picture.unlink(missing_ok=True)
    # xvfb-run -a takes the first display without a lock file, which a server just started or
    # just leaving may share: then the client aborts with "bad X server connection". A start of
    # the search of its own (-n before -a) and one more try keep that off the test.
    command = ["xvfb-run", "-n", str(100 + os.getpid() % 800), "-a", "-s", "-screen 0 1280x1024x24",
               "pvbatch", str(script), str(pvd), str(picture),
               "--time", "last", "--size", str(SIZE[0]), str(SIZE[1]), "--every-frame", str(frames)]
    print(" ".join(f"'{a}'" if " " in a else a for a in command))
    for attempt in (1, 2):
        start = time.monotonic()
        try:
            done = subprocess.run(command, capture_output=True, text=True, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            fail(f"pvbatch ran past {TIMEOUT_S} s")
        seconds = time.monotonic() - start
        if "bad X server connection" not in done.stderr or attempt == 2:
            break
        print("pvbatch found no X server (a display shared with another xvfb-run): once more")
    print(f"pvbatch: {seconds:.1f} s for {len(entries) + 1} pictures ({seconds / (len(entries) + 1):.2f} s each)")
    if done.returncode != 0:
        fail(f"pvbatch exited {done.returncode}:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}")
    if not picture.is_file():
        fail(f"pvbatch wrote no {picture}:\n{done.stdout[-3000:]}")

    try:
        with open(run / "preset.json") as f:
            magnification = float(json.load(f).get("output", {}).get("magnification", 1.0))
    except OSError:
        magnification = 1.0
    box = packing_box(pvd.parent / entries[-1], magnification)
    check_picture(picture, box[0] / box[1])

    written = sorted(frames.glob("*.png"))
    print(f"--every-frame: {len(written)} pictures, run.pvd {len(entries)} time steps")
    if len(written) != len(entries):
        fail(f"--every-frame wrote {len(written)} pictures for the {len(entries)} time steps of run.pvd")
    wrong = [p.name for p in written if png_size(p) != SIZE]
    if wrong:
        fail(f"--every-frame pictures not {SIZE[0]}×{SIZE[1]}: {', '.join(wrong)}")
    print("check_paraview: passed")


if __name__ == "__main__":
    main()
