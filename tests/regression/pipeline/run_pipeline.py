#!/usr/bin/python3
"""End-to-end test: the Tujunga case (real SRTM terrain, EPSG:32611), coarse and short,
through prep, run, post and its validate.py, asserting what must hold after any run:

  - every stage exits 0 and writes mesh.msh, georef.json, prep_report.json, monitors.h5,
    run.xdmf, sections.nc, probes.nc, sections.csv;
  - from cases/tujunga/validate.py: mesh vs raster volumes within 1 %, the run's initial water
    nodes (moved back to the CRS through georef.json) on the DEM's lake, and water + rock
    volume within 2 % over the run;
  - the maps line up with the DEM: same CRS, cell corners on DEM corners, the initial wet
    cells on the DEM's lake, the lake bed the run saw (level - initial depth) on the DEM's
    within a quarter of a DEM cell (validate.py), and the same bed with georef.json's origin
    moved by half a DEM cell not;
  - the runup line of out/runup_line.geojson lies where the DEM reaches the water surface
    (validate.py, >= 80 % of its samples); the same line shifted by one map cell east, west,
    north or south scores lower each time, and shifted by 1.5 cells (beyond the line's own
    half-cell quantization plus the check's box) below the threshold on average: the check can
    tell a misplaced line, to about a map cell (the lake bed row tells a fraction of a cell);
  - the monitors reach end_time and both gauges (at the dam and at the seed) read the
    reservoir level (760 m) within 1 m after the first step: no wave reaches them in 1 s, the
    water at rest is compressed by millimetres. (The dam gauge once sat within one element of
    the dam's face and read 766.5 m: elements joining the lake surface to the crest nodes.)
  - a second run with the same inputs writes a byte-identical monitors.h5, and a second prep a
    byte-identical mesh.msh, georef.json and prep_report.json (DESIGN).

Not asserted yet, because this version does not meet it (validate.py reports it): each
material's volume within 2 % (the first remesh moves 3-10 % of the volume between water and
rock through the rule that gives a mixed element one material; their sum holds within 2 %).

    run_pipeline.py --slidewave EXE --repo SOURCE_DIR --work SCRATCH_DIR
"""
import filecmp
import json
import os
import shutil
import subprocess
import sys

import h5py

from pipeline_stages import arguments, fresh_variant, stage

RUNUP = "runup line on the DEM (samples where the DEM spans the highest water surface)"
REQUIRED = ["landslide volume, mesh vs raster", "water volume, mesh vs raster",
            "map CRS is the DEM's (IsSame)", "map cell corners off the DEM's grid",
            "initial lake vs DEM lake (intersection over union)",
            "lake bed of the run vs the DEM: best-fit plan shift", RUNUP,
            "initial water nodes on the DEM's lake", "volume change of water + rock over the run (max)"]
LEVEL = 760.0       # m, the case's reservoir level
GAUGE_TOLERANCE = 1.0  # m
END_TIME = 1.0   # s: a few steps, enough to move the slide and sample every monitor
MESH = 60.0      # m
OVERRIDES = [f"mesh.size={MESH:g}", f"mesh.part_size.landslide={MESH:g}", f"mesh.part_size.water={MESH:g}",
             f"mesh.part_size.terrain={2 * MESH:g}", f"solver.end_time={END_TIME:g}", "solver.dt=0.1",
             "output.snapshot_interval=0.5", "output.raster_resolution=60"]




def check_runup_discriminates(repo, work, case_path):
    """The runup check of validate.py on the run's line, then on the line moved by one map cell."""
    sys.path.insert(0, os.path.join(repo, "cases", "tujunga"))
    import tomllib
    import numpy as np
    from osgeo import gdal
    import validate as tujunga
    with open(case_path, "rb") as f:
        case = tomllib.load(f)
    resolve = lambda p: os.path.normpath(os.path.join(work, p))  # noqa: E731
    dem_ds, map_ds = gdal.Open(resolve(case["terrain"]["dem"])), gdal.Open(os.path.join(work, "out", "maps", "eta_max.tif"))
    dem_gt, map_gt = dem_ds.GetGeoTransform(), map_ds.GetGeoTransform()
    with open(os.path.join(work, "build", "prep_report.json"), encoding="utf-8") as f:
        rms = json.load(f)["elevation_error"]["rms"]
    half = 0.5 * max(MESH, map_gt[1])
    points = tujunga.runup_samples(os.path.join(work, "out", "runup_line.geojson"), resolve(case["dam"]["footprint"]),
                                   0.5 * dem_gt[1], 2.0 * half, case["terrain"]["aoi"], half)
    dem, eta = tujunga.read_band(dem_ds), tujunga.read_band(map_ds)

    def share(dx, dy):
        return float(tujunga.runup_on_dem(points + (dx, dy), dem, dem_gt, eta, map_gt, half, LEVEL, rms).mean())
    placed = share(0.0, 0.0)
    cell = map_gt[1]

    def moved(distance):
        return {(dx, dy): share(dx, dy) for dx, dy in ((distance, 0), (-distance, 0), (0, distance), (0, -distance))}
    # The line is drawn on map cell edges, so the water's edge lies within half a map cell of
    # it, and the check's box reaches half a map cell plus half a DEM cell (validate.py): a
    # line moved by one map cell still has the water's edge in its box on part of its length
    # (measured: 0.97 placed; 0.93, 0.85, 0.75, 0.82 moved east, west, north, south), beyond
    # the two together (75 m at 60 m cells on the 30 m DEM) it has not.
    one_cell, farther = moved(cell), moved(1.5 * cell)
    if not placed >= 0.8:
        sys.exit(f"FAIL: runup line on the DEM for {placed:.2f} of its samples (>= 0.8)")
    if not all(v < placed for v in [*one_cell.values(), *farther.values()]):
        sys.exit(f"FAIL: a moved runup line scores as high as the placed one: {placed:.2f} placed, {one_cell}, {farther}")
    if not np.mean(list(farther.values())) < 0.8:
        sys.exit(f"FAIL: the runup check does not tell a line moved by 1.5 cells: {placed:.2f} placed, {farther}")
    print(f"runup line on the DEM: {placed:.2f} of the samples; moved by one cell: "
          + ", ".join(f"{v:.2f}" for v in one_cell.values()) + "; by 1.5 cells: "
          + ", ".join(f"{v:.2f}" for v in farther.values()))


def check_lake_bed_shift_discriminates(repo, work, case_path):
    """validate.py's lake bed check finds a run placed half a DEM cell off: the same envelopes
    with georef.json's origin moved by half a DEM cell east must come out more than a quarter
    of a cell off (the check's bound), and the run as written within it."""
    sys.path.insert(0, os.path.join(repo, "cases", "tujunga"))
    import tomllib
    import numpy as np
    import validate as tujunga
    with open(case_path, "rb") as f:
        case = tomllib.load(f)
    resolve = lambda p: os.path.normpath(os.path.join(work, p))  # noqa: E731
    with open(os.path.join(work, "build", "georef.json"), encoding="utf-8") as f:
        georef = json.load(f)
    cell = abs(georef["dem"]["geotransform"][1])
    (dx, dy), _, _, _ = tujunga.lake_bed_shift(work, case, resolve, None)
    moved = os.path.join(work, "moved")
    os.makedirs(os.path.join(moved, "build"), exist_ok=True)
    os.makedirs(os.path.join(moved, "run"), exist_ok=True)
    shutil.copyfile(os.path.join(work, "run", "envelopes.h5"), os.path.join(moved, "run", "envelopes.h5"))
    georef["origin"][0] += 0.5 * cell
    with open(os.path.join(moved, "build", "georef.json"), "w", encoding="utf-8") as f:
        json.dump(georef, f)
    (mx, my), _, _, _ = tujunga.lake_bed_shift(moved, case, resolve, None)
    if not (np.hypot(dx, dy) <= 0.25 * cell < np.hypot(mx, my)):
        sys.exit(f"FAIL: the lake bed check does not tell a run moved by half a DEM cell: ({dx}, {dy}) m placed, "
                 f"({mx}, {my}) m moved")
    print(f"lake bed vs the DEM: shift ({dx:g}, {dy:g}) m; moved by half a DEM cell east: ({mx:g}, {my:g}) m")


def main():
    a = arguments()
    case = fresh_variant(a, "tujunga", OVERRIDES)

    stage(a.slidewave, "prep", case)
    prep_files = ["mesh.msh", "georef.json", "prep_report.json"]
    for name in prep_files:
        shutil.copyfile(os.path.join(a.work, "build", name), os.path.join(a.work, name + ".first"))
    stage(a.slidewave, "prep", case)
    changed = [n for n in prep_files if not filecmp.cmp(os.path.join(a.work, n + ".first"),
                                                        os.path.join(a.work, "build", n), shallow=False)]
    if changed:
        sys.exit(f"FAIL: a second prep with the same inputs wrote different {changed}")
    stage(a.slidewave, "run", case)
    first = os.path.join(a.work, "monitors.first.h5")
    shutil.copyfile(os.path.join(a.work, "run", "monitors.h5"), first)
    stage(a.slidewave, "post", case)

    expected = ["build/mesh.msh", "build/georef.json", "build/prep_report.json", "run/monitors.h5",
                "run/run.xdmf", "out/sections.nc", "out/probes.nc", "out/sections.csv"]
    missing = [f for f in expected if not os.path.isfile(os.path.join(a.work, f))]
    if missing:
        sys.exit(f"FAIL: missing outputs {missing}")

    report = os.path.join(a.work, "out", "validation.json")
    subprocess.run([sys.executable, os.path.join(a.repo, "cases", "tujunga", "validate.py"), a.work, report],
                   check=True)
    with open(report, encoding="utf-8") as f:
        measured = {q["quantity"]: q for q in json.load(f)["quantities"]}
    missing = [name for name in REQUIRED if name not in measured]
    if missing:
        sys.exit(f"FAIL: validate.py did not report {missing}")
    failing = [measured[name] for name in REQUIRED if not measured[name]["pass"]]
    if failing:
        sys.exit("FAIL: " + "; ".join(f"{q['quantity']}: ours {q['ours']} ({q['tolerance']}) {q['note']}"
                                      for q in failing))

    check_runup_discriminates(a.repo, a.work, case)
    check_lake_bed_shift_discriminates(a.repo, a.work, case)

    with h5py.File(os.path.join(a.work, "run", "monitors.h5"), "r") as f:
        time = f["time"][()]
        gauges = {name: f[f"gauge.{name}.eta"][()] for name in ("lake", "dam")}
    if not abs(time[-1] - END_TIME) < 1e-9:
        sys.exit(f"FAIL: monitors end at t = {time[-1]} s, expected {END_TIME}")
    for name, eta in gauges.items():
        if not abs(eta[0] - LEVEL) <= GAUGE_TOLERANCE:
            sys.exit(f"FAIL: {name} gauge at t = {time[0]} s reads {eta[0]} m, the reservoir level is {LEVEL:g} m")

    stage(a.slidewave, "run", case)
    if not filecmp.cmp(first, os.path.join(a.work, "run", "monitors.h5"), shallow=False):
        sys.exit("FAIL: a second run with the same inputs wrote a different monitors.h5")
    print(f"pipeline: ok ({len(time)} rows, gauges " + ", ".join(f"{n} {e[0]:.2f} m" for n, e in gauges.items())
          + f" at t = {time[0]:g} s)")


if __name__ == "__main__":
    main()
