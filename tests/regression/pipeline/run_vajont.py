#!/usr/bin/python3
"""End-to-end test: the Vajont case (cases/vajont) at its demo mesh (60 m) for the first 4 s
of the event, through prep, run, post and its validate.py, asserting what must already hold:

  - every stage exits 0 and the monitors reach the end time;
  - the slide starts: the 90th percentile of the rock-node speed exceeds 5 m/s by 4 s (measured
    12.6 m/s; the basal layer with the body's cohesion kept it at 0.2 m/s);
  - the volumes of water, rock and both stay within 2 % of prep's mesh (validate.py's rows,
    escaped volume over the dam included).

    run_vajont.py --slidewave EXE --repo SOURCE_DIR --work SCRATCH_DIR
"""
import json
import os
import shlex
import subprocess
import sys

import h5py

from pipeline_stages import arguments, fresh_variant, stage

END_TIME = 4.0  # s: 16 steps at the demo's dt, the slide at ~10 m/s
VOLUME_ROWS = ["volume change of water over the run (max)", "volume change of rock over the run (max)",
               "volume change of water + rock over the run (max)"]
SPEED_ROW = "slide peak speed (90th percentile of rock nodes)"
MIN_SPEED = 5.0  # m/s by END_TIME




def demo_overrides(repo):
    """The demo resolution's overrides, read from the case's Makefile (VARIANT_demo)."""
    with open(os.path.join(repo, "cases", "vajont", "Makefile"), encoding="utf-8") as f:
        text = f.read().replace("\\\n", " ")
    line = next(l for l in text.splitlines() if l.startswith("VARIANT_demo"))
    return shlex.split(line.split(":=", 1)[1])  # shell words, as make hands them to case_variant.py


def main():
    a = arguments()
    overrides = [o for o in demo_overrides(a.repo) if not o.startswith("solver.threads")]
    case = fresh_variant(a, "vajont", [*overrides, f"solver.end_time={END_TIME:g}", "solver.threads=1"])
    for name in ("prep", "run", "post"):
        stage(a.slidewave, name, case)
    report = os.path.join(a.work, "out", "validation.json")
    subprocess.run([sys.executable, os.path.join(a.repo, "cases", "vajont", "validate.py"), a.work, report],
                   check=True, capture_output=True)
    with open(report, encoding="utf-8") as f:
        measured = {q["quantity"]: q for q in json.load(f)["quantities"]}
    failing = [measured[name] for name in VOLUME_ROWS if not measured[name]["pass"]]
    if failing:
        sys.exit("FAIL: " + "; ".join(f"{q['quantity']}: {q['ours']} % ({q['note']})" for q in failing))
    speed = measured[SPEED_ROW]["ours"]
    if not (speed is not None and speed > MIN_SPEED):
        sys.exit(f"FAIL: the slide's 90th percentile speed is {speed} m/s by {END_TIME:g} s (> {MIN_SPEED:g})")
    with h5py.File(os.path.join(a.work, "run", "monitors.h5"), "r") as f:
        end = float(f["time"][-1])
    if not abs(end - END_TIME) < 1e-9:
        sys.exit(f"FAIL: monitors end at t = {end} s, expected {END_TIME:g}")
    print(f"vajont pipeline: ok (rock 90th percentile {speed:.1f} m/s by {END_TIME:g} s; volume changes "
          + ", ".join(f"{measured[n]['ours']:.2f} %" for n in VOLUME_ROWS) + ")")


if __name__ == "__main__":
    main()
