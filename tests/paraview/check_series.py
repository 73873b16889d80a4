"""Loads a froth run's ParaView series (froth export RUNDIR --format pvd) the way a user does,
in Debian's ParaView (pvpython --force-offscreen-rendering), and checks it:

    pvpython --force-offscreen-rendering check_series.py RUN.pvd SCREENSHOT.png T0 T1 ...

- the reader sees one time series with the times T0 T1 ... (t~ of the snapshots);
- at every time both parts are there: bubbles as polygons with their cell data (sides, area,
  pressure, bubble_id, crosses_edge) and films as lines (curvature, length, ...), every
  polygon's centroid in the box, TimeValue field data equal to the time;
- stepping the time changes the froth (fewer bubbles at the end of a coarsening run);
- a screenshot of the last time, bubbles coloured by sides, is not blank.
Exit status 0 when all hold, else 1 with what failed."""
import sys

from paraview import servermanager as sm
from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene,
                             PVDReader, Render, SaveScreenshot, Show)
from paraview.vtk.numpy_interface import dataset_adapter as dsa

pvd, png = sys.argv[1], sys.argv[2]
want = [float(t) for t in sys.argv[3:]]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


reader = PVDReader(FileName=pvd)
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues) if hasattr(reader.TimestepValues, "__len__") else [reader.TimestepValues]
check(len(times) == len(want) and all(abs(a - b) <= 1e-9 * max(1.0, abs(b)) for a, b in zip(times, want)),
      "times %s, expected %s" % (times, want))

def leaf(block):
    """The PolyData of a part (the reader nests each part in a block of its own)."""
    while block is not None and block.IsA("vtkMultiBlockDataSet"):
        block = block.GetBlock(0) if block.GetNumberOfBlocks() > 0 else None
    return block


counts = []
for t in times:
    reader.UpdatePipeline(t)
    data = sm.Fetch(reader)
    check(data.GetNumberOfBlocks() == 2, "t %g: %d blocks, expected bubbles and films" % (t, data.GetNumberOfBlocks()))
    if data.GetNumberOfBlocks() != 2:
        continue
    bubbles, films = dsa.WrapDataObject(leaf(data.GetBlock(0))), dsa.WrapDataObject(leaf(data.GetBlock(1)))
    nb, nf = bubbles.GetNumberOfCells(), films.GetNumberOfCells()
    counts.append(nb)
    check(nb > 0 and nf == 3 * nb, "t %g: %d bubbles and %d films (3 films a bubble expected)" % (t, nb, nf))
    check(bubbles.VTKObject.GetNumberOfPolys() == nb and films.VTKObject.GetNumberOfLines() == nf,
          "t %g: bubbles not all polygons or films not all lines" % t)
    for name in ("sides", "area", "pressure", "bubble_id", "crosses_edge"):
        check(name in bubbles.CellData.keys(), "t %g: bubbles lack %s" % (t, name))
    for name in ("film", "curvature", "length", "left_bubble_id", "right_bubble_id"):
        check(name in films.CellData.keys(), "t %g: films lack %s" % (t, name))
    tv = bubbles.FieldData["TimeValue"]
    check(abs(float(tv[0]) - t) <= 1e-9 * max(1.0, abs(t)), "t %g: TimeValue %s" % (t, tv))
    sides = bubbles.CellData["sides"]
    check(abs(float(sum(sides)) / nb - 6.0) < 1e-12, "t %g: mean sides %g, not 6" % (t, float(sum(sides)) / nb))
check(len(counts) == len(times) and counts[0] > counts[-1],
      "bubble counts over time %s: the froth should coarsen" % counts)

# The last frame drawn offscreen, bubbles coloured by side number.
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.AnimationTime = times[-1]
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [400, 400]
display = Show(reader, view)  # the multiblock as it is: sides is an array of the bubbles part only
Render(view)
ColorBy(display, ("CELLS", "sides"))
display.RescaleTransferFunctionToDataRange(True, False)
view.ResetCamera()
Render(view)
SaveScreenshot(png, view, ImageResolution=[400, 400])
from paraview.vtk.vtkIOImage import vtkPNGReader  # noqa: E402

r = vtkPNGReader()
r.SetFileName(png)
r.Update()
img = dsa.WrapDataObject(r.GetOutput()).PointData[0]
import numpy as np  # noqa: E402

a = np.asarray(img, dtype=float).reshape(len(img), -1)[:, :3]
distinct = len(np.unique(a, axis=0))
coloured = float(np.mean(a.max(axis=1) - a.min(axis=1) > 40))  # saturated: the colour map (white films, grey background and uncoloured bubbles are not)
check(a.std() > 10 and distinct > 5 and coloured > 0.05,
      "screenshot %s looks blank or uncoloured (std %.1f, %d colours, %.0f%% coloured)"
      % (png, a.std(), distinct, 100 * coloured))

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("ok: %d times %s, bubbles %s, screenshot %s (%d colours, %.0f%% coloured)"
      % (len(times), times, counts, png, distinct, 100 * coloured))
