#!/usr/bin/python3
"""scripts/validation_report.py on a scratch repository of fake cases.

    test_validation_report.py --script scripts/validation_report.py --work SCRATCH

Each fake case's Makefile copies a prepared result.json to out/validation.json (the contract of
cases/README.md) or fails, so the test checks what the report says, not any physics:
  passing   one quantity inside its tolerance, per-stage resources, one plot written and one
            listed but missing;
  failing   a quantity out of its tolerance and one that could not be measured (ours null);
  broken    make fails, and an out/validation.json of an earlier run is still there: the
            report shows the log's tail, never the stale numbers;
  lab       two runs with their own resources (cases/lab.mk): run times summed, memory max;
  toolong   its default resolution declared unable to finish (validate-plan): not run, its
            make never called;
  never     (only with --no-run) no result at all: not run.
Then: the exit status (1: something fails), re-aggregating with --no-run gives the same bytes
(the file depends on the results only, not on which invocation made them),
no date and no machine path in the file, stale plots removed, --case re-runs only that case
while the report still lists all, and an unknown --case is exit 3.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

FAILURES = []


def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        FAILURES.append(what)


def quantity(name, ours, passed, error=0.0):
    return {"quantity": name, "ours": ours, "reference": "ref", "error": error, "tolerance": "<= 1",
            "unit": "m", "pass": passed, "note": ""}


def stage(wall, memory_mb):
    return {"wall_seconds": wall, "peak_memory_mb": memory_mb, "cpu_percent": 50, "command": "slidewave run r/case.toml"}


COPY_RULE = "validate:\n\t@mkdir -p out && cp result.json out/validation.json && touch made\n"
PLAN_RULE = "validate-plan:\n\t@echo r\n\t@echo '{reason}'\n"


def make_case(cases, name, rules, result=None, files=None):
    folder = os.path.join(cases, name)
    os.makedirs(folder)
    with open(os.path.join(folder, "Makefile"), "w", encoding="utf-8") as f:
        f.write("# fake case: writes out/validation.json\n" + rules)
    if result is not None:
        with open(os.path.join(folder, "result.json"), "w", encoding="utf-8") as f:
            json.dump(result, f)
    for rel, text in (files or {}).items():
        os.makedirs(os.path.dirname(os.path.join(folder, rel)), exist_ok=True)
        with open(os.path.join(folder, rel), "w", encoding="utf-8") as f:
            f.write(text)
    return folder


def build_scratch(root):
    shutil.rmtree(root, ignore_errors=True)
    cases = os.path.join(root, "cases")
    make_case(cases, "passing", COPY_RULE + PLAN_RULE.format(reason=""),
              {"case": "passing", "resolution": "r", "reference": "the truth", "quantities": [quantity("depth", 1.0, True)],
               "resources": {"prep": stage(2.0, 80.0), "run": stage(42.0, 95.5), "post": stage(3.0, 70.0)},
               "plots": ["out/plot.png", "out/missing.png"]},
              {"out/plot.png": "not really a png\n"})
    make_case(cases, "failing", COPY_RULE,
              {"case": "failing", "resolution": "r", "quantities": [quantity("speed", 3.0, True),
                                                                     quantity("runup", 9.0, False, error=8.0),
                                                                     quantity("volume", None, False, error=None)]})
    make_case(cases, "broken", "validate:\n\t@echo 'boom: the solver diverged at t = 0.3 s'; exit 2\n",
              files={"out/validation.json": json.dumps({"case": "broken", "resolution": "r",
                                                        "quantities": [quantity("STALE-NUMBER", 1.0, True)]})})
    old = os.path.join(cases, "broken", "out", "validation.json")
    os.utime(old, (1.0e9, 1.0e9))
    make_case(cases, "lab", COPY_RULE,
              {"case": "lab", "resolution": "r", "quantities": [quantity("slope", 1.0, True)],
               "resources": {"a": {"prep": stage(1.0, 60.0), "run": stage(10.0, 100.0)},
                             "b": {"prep": stage(1.0, 60.0), "run": stage(20.0, 120.0)}}})
    make_case(cases, "toolong", COPY_RULE + PLAN_RULE.format(reason="1e6 nodes: 3 days here"),
              {"case": "toolong", "resolution": "r", "quantities": [quantity("x", 1.0, True)]})
    os.makedirs(os.path.join(root, "docs", "validation"))
    with open(os.path.join(root, "docs", "validation", "gone-r-old.png"), "w", encoding="utf-8") as f:
        f.write("a plot no case lists any more\n")
    exe = os.path.join(root, "build", "cli", "slidewave")
    os.makedirs(os.path.dirname(exe))
    with open(exe, "w", encoding="utf-8") as f:
        f.write("#!/bin/sh\necho 'slidewave 9.9.9-test'\n")
    os.chmod(exe, 0o755)
    return exe


def report(script, root, *args):
    # No git repository: the scratch folder lies inside the project's build tree.
    env = dict(os.environ, GIT_DIR=os.path.join(root, "no-git"))
    result = subprocess.run([sys.executable, script, "--root", root, *args], capture_output=True, text=True, env=env)
    with open(os.path.join(root, "docs", "validation.md"), encoding="utf-8") as f:
        return result.returncode, f.read(), result.stdout + result.stderr


def row(text, name):
    found = [line for line in text.splitlines() if line.startswith(f"| {name} |")]
    return found[0] if found else ""


def section(text, name):
    return text.split(f"## {name}\n", 1)[1].split("\n## ", 1)[0] if f"## {name}\n" in text else ""


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--script", required=True)
    parser.add_argument("--work", required=True)
    args = parser.parse_args()
    root = os.path.abspath(args.work)
    exe = build_scratch(root)

    status, text, output = report(args.script, root, "--slidewave", exe)
    print(output)
    check(status == 1, f"exit status 1 when a case fails or did not complete (got {status})")
    check("| passing | r | 1 / 1 | 42 s | 96 MB |" in row(text, "passing"), "passing: 1 / 1, its run's wall time and memory: " + row(text, "passing"))
    check("prep 2 s wall, 80 MB peak" in section(text, "passing") and "post 3 s wall" in section(text, "passing"),
          "passing: every stage's wall time and memory in its section")
    check("![passing: passing-r-plot.png](validation/passing-r-plot.png)" in text
          and os.path.isfile(os.path.join(root, "docs", "validation", "passing-r-plot.png")), "passing: its plot copied and linked")
    check("not written: `out/missing.png`" in text, "passing: a listed plot that is missing is said so")
    check(not os.path.exists(os.path.join(root, "docs", "validation", "gone-r-old.png")), "a plot no case lists is removed")
    check("| failing | r | 1 / 3 |" in row(text, "failing"), "failing: 1 of 3 quantities pass: " + row(text, "failing"))
    failing = section(text, "failing")
    check("| runup | 9 | ref | 8 | <= 1 | m | **FAIL** |" in failing, "failing: the out-of-tolerance quantity is FAIL")
    check("| volume | -- | ref | -- | <= 1 | m | **FAIL** |" in failing, "failing: the unmeasured quantity is -- and FAIL")
    check("did not complete" in row(text, "broken") and "boom: the solver diverged" in section(text, "broken"),
          "broken: did not complete, with the tail of its log")
    check("STALE-NUMBER" not in text, "broken: the stale out/validation.json of an earlier run is not shown")
    check("| lab | r | 1 / 1 | 30 s (2 runs) | 120 MB |" in row(text, "lab"), "lab: run times summed, peak memory the largest: " + row(text, "lab"))
    check("a run 10 s wall" in section(text, "lab") and "b run 20 s wall" in section(text, "lab"), "lab: each run's stages listed")
    check("not run" in row(text, "toolong") and "1e6 nodes: 3 days here" in section(text, "toolong")
          and not os.path.exists(os.path.join(root, "cases", "toolong", "made")), "toolong: not run, with its reason, make not called")
    check("slidewave 9.9.9-test" in text, "the executable's --version is stated")
    check(root not in text and not re.search(r"20\d\d-\d\d-\d\d|\d\d:\d\d:\d\d", text), "no machine path, date or time in the report")

    status2, again, _ = report(args.script, root, "--no-run", "--slidewave", exe)
    check(again == text and status2 == status, "--no-run on the same results writes the same bytes and status")

    os.remove(os.path.join(root, "cases", "failing", "made"))
    os.remove(os.path.join(root, "cases", "passing", "made"))
    status3, only, _ = report(args.script, root, "--case", "failing", "--slidewave", exe)
    check(os.path.exists(os.path.join(root, "cases", "failing", "made"))
          and not os.path.exists(os.path.join(root, "cases", "passing", "made")), "--case runs that case only")
    check(section(only, "passing") == section(text, "passing") and "did not complete" in row(only, "broken"),
          "--case: the other cases are still listed as their last make left them")

    shutil.rmtree(os.path.join(root, "build", "validation"))
    os.makedirs(os.path.join(root, "cases", "never"))
    with open(os.path.join(root, "cases", "never", "Makefile"), "w", encoding="utf-8") as f:
        f.write(COPY_RULE)
    _, fresh, _ = report(args.script, root, "--no-run", "--slidewave", exe)
    check("not run" in row(fresh, "never"), "never: a case without out/validation.json is not run")

    status4, _, output4 = report(args.script, root, "--case", "nosuchcase", "--slidewave", exe)
    check(status4 == 3 and "nosuchcase" in output4, "an unknown --case: exit 3 naming it")

    print(f"{len(FAILURES)} check(s) failed" if FAILURES else "all checks pass")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
