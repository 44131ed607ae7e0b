"""Opens the runs written by write_sample_run with ParaView's own XDMF reader (pvpython),
as a user would, and checks that every time step loads with the expected number of points
and cells, the expected arrays, and the velocity values.

usage: pvpython paraview_opens_run.py FOLDER EXPECTED.txt
EXPECTED.txt: lines "dim time points cells max_velocity_x" (write_sample_run's output)."""
import math
import sys

from paraview import servermanager
from paraview.simple import XDMFReader

folder, expected_file = sys.argv[1], sys.argv[2]
expected = {}
for line in open(expected_file):
    dim, time, points, cells, vmax = line.split()
    expected.setdefault(int(dim), []).append((float(time), int(points), int(cells), float(vmax)))

failures = []
for dim, steps in sorted(expected.items()):
    reader = XDMFReader(FileNames=[f"{folder}/run{dim}d/run.xdmf"])
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues)
    if [round(t, 12) for t in times] != [round(s[0], 12) for s in steps]:
        failures.append(f"{dim}D: time steps {times}, expected {[s[0] for s in steps]}")
        continue
    for time, points, cells, vmax in steps:
        reader.UpdatePipeline(time)
        data = servermanager.Fetch(reader)
        where = f"{dim}D t={time}"
        if data.GetNumberOfPoints() != points or data.GetNumberOfCells() != cells:
            failures.append(f"{where}: {data.GetNumberOfPoints()} points {data.GetNumberOfCells()} cells, "
                            f"expected {points} and {cells}")
        names = {data.GetPointData().GetArrayName(i) for i in range(data.GetPointData().GetNumberOfArrays())}
        for name in ("velocity", "pressure", "node_material", "node_kind", "free_surface", "isolated"):
            if name not in names:
                failures.append(f"{where}: no point array {name}")
        if data.GetCellData().GetArray("element_material") is None:
            failures.append(f"{where}: no cell array element_material")
        velocity = data.GetPointData().GetArray("velocity")
        if velocity is not None and not math.isclose(velocity.GetRange(0)[1], vmax, rel_tol=1e-12):
            failures.append(f"{where}: max velocity x {velocity.GetRange(0)[1]}, expected {vmax}")
        cell_type = 10 if dim == 3 else 5  # VTK_TETRA, VTK_TRIANGLE
        if cells and data.GetCellType(0) != cell_type:
            failures.append(f"{where}: cell type {data.GetCellType(0)}, expected {cell_type}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("ParaView read", sum(len(s) for s in expected.values()), "time steps as expected")
