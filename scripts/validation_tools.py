"""Small helpers for the validation scripts of cases/<case>/ (the contract: cases/README.md).

A case's script measures its quantities from run/ and out/ files and writes
out/validation.json with `write_validation`. Each quantity is compared against the reference
by one of three rules, so that `error` and `pass` mean the same thing in every case:

  within(lo, hi)     an accepted range (observations spread, e.g. 15-30 m/s): error is the
                     distance outside the range (0 inside), in the quantity's unit;
  near(ref, tol)     a value with an absolute tolerance: error = ours - ref;
  at_least(lo)       a lower bound (e.g. "above +40 m"): error = min(ours - lo, 0).

A quantity that could not be measured (the run never overtopped, the column is missing) has
ours = None, pass = false and a note saying why: a missing number never passes.

Run time and memory come from /usr/bin/time -v logs the case Makefiles write (stage_resources).
Uses only the Python standard library, so every case script can import it.
"""
import json
import math
import os
import re


def _finite(value):
    return value is not None and isinstance(value, (int, float)) and math.isfinite(value)


def _entry(quantity, ours, unit, reference, tolerance, error, passed, note):
    return {"quantity": quantity, "ours": ours if _finite(ours) else None, "reference": reference,
            "error": error if _finite(error) else None, "tolerance": tolerance, "unit": unit,
            "pass": bool(passed) and _finite(ours), "note": note}


def within(quantity, ours, lo, hi, unit, reference, note=""):
    if not _finite(ours):
        return _entry(quantity, None, unit, reference, f"within [{lo:g}, {hi:g}]", None, False, note)
    error = 0.0 if lo <= ours <= hi else (ours - hi if ours > hi else ours - lo)
    return _entry(quantity, ours, unit, reference, f"within [{lo:g}, {hi:g}]", error, error == 0.0, note)


def near(quantity, ours, ref, tol, unit, reference, note=""):
    if not _finite(ours):
        return _entry(quantity, None, unit, reference, f"|ours - {ref:g}| <= {tol:g}", None, False, note)
    error = ours - ref
    return _entry(quantity, ours, unit, reference, f"|ours - {ref:g}| <= {tol:g}", error, abs(error) <= tol, note)


def at_least(quantity, ours, lo, unit, reference, note=""):
    if not _finite(ours):
        return _entry(quantity, None, unit, reference, f">= {lo:g}", None, False, note)
    error = min(ours - lo, 0.0)
    return _entry(quantity, ours, unit, reference, f">= {lo:g}", error, ours >= lo, note)


def at_most(quantity, ours, hi, unit, reference, note=""):
    if not _finite(ours):
        return _entry(quantity, None, unit, reference, f"<= {hi:g}", None, False, note)
    error = max(ours - hi, 0.0)
    return _entry(quantity, ours, unit, reference, f"<= {hi:g}", error, ours <= hi, note)


_WALL = re.compile(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (.*)")
_RSS = re.compile(r"Maximum resident set size \(kbytes\): (\d+)")
_COMMAND = re.compile(r'Command being timed: "(.*)"')
_CPU = re.compile(r"Percent of CPU this job got: (\d+)%")
_USER = re.compile(r"User time \(seconds\): ([\d.]+)")
_SYSTEM = re.compile(r"System time \(seconds\): ([\d.]+)")
_RESTART_LOG = re.compile(r"run-partial-restart(?:-(\d+))?\.time")


def _seconds(clock):
    parts = [float(p) for p in clock.strip().split(":")]
    seconds = 0.0
    for p in parts:
        seconds = seconds * 60.0 + p
    return seconds


def _portable(command):
    """The timed command with every absolute path by its name only (the reports are
    committed: no machine paths; the executable may follow `nice -n 10`), e.g.
    `slidewave run --threads 2 demo/case.toml`."""
    words = command.split()
    return " ".join([os.path.basename(w) if i == 0 or w.startswith("/") else w for i, w in enumerate(words)
                     if not (i > 0 and w.startswith("--progress"))])


def read_time_log(path):
    """The figures of one `/usr/bin/time -v` log: wall time (s), CPU time (user + system, s),
    the share of a CPU the job got (%), peak memory (MB) and the command (no machine paths)."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    wall, rss, command, cpu = _WALL.search(text), _RSS.search(text), _COMMAND.search(text), _CPU.search(text)
    user, system = _USER.search(text), _SYSTEM.search(text)
    return {"wall_seconds": _seconds(wall.group(1)) if wall else None,
            "peak_memory_mb": int(rss.group(1)) / 1024.0 if rss else None,
            "cpu_percent": int(cpu.group(1)) if cpu else None,
            "cpu_seconds": float(user.group(1)) + float(system.group(1)) if user and system else None,
            "command": _portable(command.group(1)) if command else None}


def partial_run_logs(log_dir):
    """The time logs of a run made in pieces by cases/vajont's `run-partial` target, in order:
    run-partial.time (the first piece), then run-partial-restart.time, run-partial-restart-2.time,
    ... (each RESTART=1 piece goes on from the previous one's checkpoint)."""
    first = os.path.join(log_dir, "run-partial.time")
    if not os.path.isfile(first):
        return []
    restarts = []
    for name in os.listdir(log_dir):
        match = _RESTART_LOG.fullmatch(name)
        if match:
            restarts.append((int(match.group(1) or 1), os.path.join(log_dir, name)))
    return [first] + [path for _, path in sorted(restarts)]


def partial_run_resources(log_dir):
    """The run stage of a partial run, summed over its pieces (partial_run_logs): wall and CPU
    time added, the CPU share of the sum, the largest peak memory, the number of pieces and
    the first piece's command; marked partial. None when there is no partial run log."""
    pieces = [read_time_log(path) for path in partial_run_logs(log_dir)]
    if not pieces:
        return None

    def total(key):
        values = [p[key] for p in pieces]
        return None if any(v is None for v in values) else round(sum(values), 3)  # the logs' 0.01 s, no float noise
    wall, cpu = total("wall_seconds"), total("cpu_seconds")
    memory = [p["peak_memory_mb"] for p in pieces if p["peak_memory_mb"] is not None]
    return {"wall_seconds": wall, "peak_memory_mb": max(memory) if memory else None,
            "cpu_percent": round(100.0 * cpu / wall) if wall and cpu is not None else None,
            "cpu_seconds": cpu, "command": pieces[0]["command"], "partial": True, "pieces": len(pieces)}


def stage_resources(log_dir, stages=("prep", "run", "post")):
    """The figures of each stage from its `/usr/bin/time -v` log (read_time_log). A run
    stage without its completion stamp (logs/run.time) but with partial run logs gets the
    partial run's figures (partial_run_resources), marked partial."""
    resources = {}
    for stage in stages:
        path = os.path.join(log_dir, stage + ".time")
        figures = read_time_log(path) if os.path.exists(path) else (
            partial_run_resources(log_dir) if stage == "run" else None)
        if figures is not None:
            resources[stage] = figures
    return resources


def run_status(res_dir, end_time):
    """Whether the run finished (its last monitor row is at the end time, or the run stage's
    time log, the completion stamp of cases/pipeline.mk, exists) and the last event time in
    run/monitors.h5: a stopped run is validated as partial."""
    reached = None
    try:
        import h5py
        with h5py.File(os.path.join(res_dir, "run", "monitors.h5"), "r") as f:
            reached = round(float(f["time"][-1]), 6) if len(f["time"]) else None
    except (OSError, KeyError, ImportError):
        pass
    reached_end = reached is not None and reached >= float(end_time) - 1e-6
    return {"complete": reached_end or os.path.isfile(os.path.join(res_dir, "logs", "run.time")),
            "reached_time_s": reached, "end_time_s": float(end_time)}


def write_validation(path, case, resolution, quantities, **extra):
    """out/validation.json: {case, resolution, quantities: [...], ...extra}, written atomically.
    With extra run={"complete": False, ...} (run_status), the document is partial."""
    document = {"case": case, "resolution": resolution, "quantities": quantities}
    document.update(extra)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".partial"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(document, f, indent=2, sort_keys=False, allow_nan=False)
        f.write("\n")
    os.replace(tmp, path)
    failed = [q["quantity"] for q in quantities if not q["pass"]]
    run = document.get("run", {})
    partial = "" if run.get("complete", True) else (
        f" (PARTIAL: the run stopped at t = {run.get('reached_time_s')} s of {run.get('end_time_s')} s)")
    print(f"{case} ({resolution}){partial}: {len(quantities) - len(failed)}/{len(quantities)} quantities pass"
          + (f"; failing: {', '.join(failed)}" if failed else ""))
    run_figures = document.get("resources", {}).get("run") or {}
    if run_figures.get("partial") and run_figures.get("wall_seconds") is not None:
        print(f"  run: {describe_resources(run_figures)}")


def format_table(document):
    """The quantities of a validation.json as a plain-text table (for terminals and logs)."""
    rows = [("quantity", "ours", "reference", "tolerance", "unit", "pass")]
    for q in document["quantities"]:
        ours = "--" if q["ours"] is None else f"{q['ours']:.4g}"
        rows.append((q["quantity"], ours, str(q["reference"]), q["tolerance"], q["unit"],
                     "pass" if q["pass"] else "FAIL"))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    passed = sum(1 for q in document["quantities"] if q["pass"])
    lines.append(f"{document['case']} ({document['resolution']}): {passed}/{len(document['quantities'])} pass")
    run = document.get("run", {})
    if not run.get("complete", True):
        lines.append(f"  PARTIAL: the run stopped at t = {run.get('reached_time_s')} s of {run.get('end_time_s')} s")
    for stage, r in document.get("resources", {}).items():
        if r.get("wall_seconds") is not None:
            lines.append(f"  {stage}: {describe_resources(r)}" + (f" ({r['command']})" if r.get("command") else ""))
    return "\n".join(lines)


def describe_resources(figures):
    """One stage's figures as text: wall time, CPU, peak memory, and for a partial run over how
    many pieces they were summed."""
    text = f"{figures['wall_seconds']:.1f} s wall"
    if figures.get("cpu_seconds") is not None:
        text += f", {figures['cpu_seconds']:.1f} s CPU"
    if figures.get("cpu_percent") is not None:
        text += f" ({figures['cpu_percent']} %)"
    if figures.get("peak_memory_mb") is not None:
        text += f", {figures['peak_memory_mb']:.0f} MB peak memory"
    if figures.get("partial"):
        text += f"; partial run, {figures['pieces']} piece{'s' if figures['pieces'] != 1 else ''} summed"
    return text


if __name__ == "__main__":
    import sys
    with open(sys.argv[1], encoding="utf-8") as f:
        print(format_table(json.load(f)))
