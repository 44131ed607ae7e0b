#!/usr/bin/python3
"""End-to-end test: the Tujunga case (real SRTM terrain, EPSG:32611), coarse and short,
through prep, run, post and its validate.py, asserting what must hold after any run:

  - every stage exits 0 and writes mesh.msh, georef.json, prep_report.json, monitors.h5,
    run.xdmf, sections.nc, probes.nc, sections.csv;
  - from cases/tujunga/validate.py: mesh vs raster volumes within 1 %, the run's initial water
    nodes (moved back to the CRS through georef.json) on the DEM's lake, and water + rock
    volume within 2 % over the run;
  - the monitors reach end_time and the lake gauge reads the reservoir level (760 m) within a
    quarter of the mesh size after the first step;
  - a second run with the same inputs writes a byte-identical monitors.h5 (DESIGN).

Not asserted yet, because this version does not meet them (validate.py reports both):
the maps of DESIGN (`slidewave run` writes no run/envelopes.h5, so post writes no
out/maps/), and each material's volume within 2 % (the first remesh moves 3-5 % of the
volume between water and rock through the rule that gives a mixed element one material).

    run_pipeline.py --slidewave EXE --repo SOURCE_DIR --work SCRATCH_DIR
"""
import argparse
import filecmp
import json
import os
import shutil
import subprocess
import sys

import h5py

REQUIRED = ["landslide volume, mesh vs raster", "water volume, mesh vs raster",
            "initial water nodes on the DEM's lake", "volume change of water + rock over the run (max)"]
END_TIME = 1.0   # s: a few steps, enough to move the slide and sample every monitor
MESH = 60.0      # m
OVERRIDES = [f"mesh.size={MESH:g}", f"mesh.part_size.landslide={MESH:g}", f"mesh.part_size.water={MESH:g}",
             f"mesh.part_size.terrain={2 * MESH:g}", f"solver.end_time={END_TIME:g}", "solver.dt=0.1",
             "output.snapshot_interval=0.5", "output.raster_resolution=60"]


def stage(exe, name, case, extra=()):
    command = [exe, name, "--progress=never", "--overwrite", *extra, case]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"FAIL: {' '.join(command)} exited {result.returncode}\n{result.stdout}\n{result.stderr}")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--slidewave", required=True)
    p.add_argument("--repo", required=True)
    p.add_argument("--work", required=True)
    a = p.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    case = os.path.join(a.work, "case.toml")
    subprocess.run([sys.executable, os.path.join(a.repo, "scripts", "case_variant.py"),
                    os.path.join(a.repo, "cases", "tujunga", "case.toml"), case, *OVERRIDES], check=True)

    stage(a.slidewave, "prep", case)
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

    with h5py.File(os.path.join(a.work, "run", "monitors.h5"), "r") as f:
        time = f["time"][()]
        eta = f["gauge.lake.eta"][()]
    if not abs(time[-1] - END_TIME) < 1e-9:
        sys.exit(f"FAIL: monitors end at t = {time[-1]} s, expected {END_TIME}")
    if not abs(eta[0] - 760.0) <= MESH / 4:
        sys.exit(f"FAIL: lake gauge at t = {time[0]} s reads {eta[0]} m, the reservoir level is 760 m")

    stage(a.slidewave, "run", case)
    if not filecmp.cmp(first, os.path.join(a.work, "run", "monitors.h5"), shallow=False):
        sys.exit("FAIL: a second run with the same inputs wrote a different monitors.h5")
    print(f"pipeline: ok ({len(time)} rows, lake gauge {eta[0]:.2f} m at t = {time[0]:g} s)")


if __name__ == "__main__":
    main()
