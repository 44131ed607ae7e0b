#!/usr/bin/python3
"""`make validate`: run every case's `validate` target and write docs/validation.md.

    validation_report.py [--slidewave EXE] [--res RES] [--case NAME ...] [--no-run]
                         [--force] [--timeout SECONDS]

A case takes part when its Makefile has a `validate` target (cases/README.md is the
contract): this script runs `make -C cases/NAME validate SLIDEWAVE=EXE [RES=RES]` (its
default resolution: the CI or medium one), then reads cases/NAME/out/validation.json and
writes one table per case (quantity, ours, reference, error, tolerance, pass/fail) with the
case's plots, copied to docs/validation/. A case whose make fails is reported with the tail of
its log (build/validation/NAME.log) instead of a table: a stale validation.json from an earlier
run is never shown as current. --no-run only aggregates the JSON files already there.

A resolution that its case's Makefile declares unable to finish here yet (NOT_RUN_<res>,
cases/pipeline.mk) is reported as "not run" with that reason, unless --force. A case still
running after --timeout seconds is stopped and reported with the simulated time it reached.

docs/validation.md is generated: never edit it by hand; re-run `make validate`.
Exit status 1 when a case did not complete or a quantity failed, after writing the report.
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
CASES = os.path.join(ROOT, "cases")
DOCS = os.path.join(ROOT, "docs")
LOGS = os.path.join(ROOT, "build", "validation")


def takes_part(folder):
    """A case follows the contract when its Makefile (or ../pipeline.mk it includes) writes
    out/validation.json from a `validate` target. Some cases use `validate` for
    `slidewave validate` only: they are listed as not taking part, not run."""
    with open(os.path.join(folder, "Makefile"), encoding="utf-8") as f:
        text = f.read()
    return ("include ../pipeline.mk" in text or "include ../lab.mk" in text
            or ("validate:" in text and "out/validation.json" in text))


def cases_with_validate():
    found, other = [], []
    for name in sorted(os.listdir(CASES)):
        folder = os.path.join(CASES, name)
        if os.path.isfile(os.path.join(folder, "Makefile")):
            (found if takes_part(folder) else other).append(name)
    return found, other


def make_args(name, slidewave, res):
    args = ["-C", os.path.join(CASES, name)]
    if slidewave:
        args.append(f"SLIDEWAVE={slidewave}")
    if res:
        args.append(f"RES={res}")
    return args


def validate_plan(name, slidewave, res):
    """(resolution folder, reason not to run it, ["res: reason" of the other resolutions not
    run]) from the case's Makefile (cases/pipeline.mk); (None, "", []) for other rules."""
    result = subprocess.run(["make", "-s", "--no-print-directory", *make_args(name, slidewave, res), "validate-plan"],
                            capture_output=True, text=True)
    if result.returncode != 0:
        return None, "", []
    lines = result.stdout.splitlines() + ["", ""]
    return lines[0].strip() or None, lines[1].strip(), [line.strip() for line in lines[2:] if line.strip()]


def reached_time(name, folder):
    """Last simulated time in the case's run/monitors.h5 (None when unreadable)."""
    path = os.path.join(CASES, name, folder or ".", "run", "monitors.h5")
    try:
        import h5py
        with h5py.File(path, "r") as f:
            return float(f["time"][-1]) if len(f["time"]) else None
    except (OSError, KeyError, ImportError):
        return None


def run_case(name, slidewave, res, timeout):
    os.makedirs(LOGS, exist_ok=True)
    command = ["make", "--no-print-directory", *make_args(name, slidewave, res), "validate"]
    log_path = os.path.join(LOGS, name + ".log")
    started = time.time()
    print(f"validate: {name}: make {' '.join(command[2:])} (log: {os.path.relpath(log_path, ROOT)})", flush=True)
    with open(log_path, "w", encoding="utf-8") as log:
        # Its own process group, so that a timeout stops make and the stage it runs.
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            status = process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGTERM)
            process.wait()
            status = "timeout"
    return status, time.time() - started, log_path, started


def source_and_build(slidewave):
    """Which source and executable the numbers come from (no dates: the report is committed)."""
    def output(command):
        try:
            return subprocess.run(command, capture_output=True, text=True, timeout=30).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    commit = output(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"]) or "unknown"
    dirty = " with uncommitted changes" if output(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"]) else ""
    version = output([slidewave, "--version"]).splitlines()[0] if slidewave and output([slidewave, "--version"]) else ""
    return f"Source: commit `{commit}`{dirty}; executable: `{version or 'not given'}`."


def fmt(value):
    if value is None:
        return "--"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return f"{value:.4g}"
    return str(value).replace("|", "\\|")


def copy_plots(name, document):
    links = []
    out_dir = os.path.join(DOCS, "validation")
    for rel in document.get("plots", []):
        source = os.path.join(CASES, name, rel)
        if not os.path.isfile(source):
            continue
        os.makedirs(out_dir, exist_ok=True)
        target = f"{name}-{document.get('resolution', '')}-{os.path.basename(rel)}"
        shutil.copyfile(source, os.path.join(out_dir, target))
        links.append(f"validation/{target}")
    return links


def partial_note(document):
    """'' for a finished run; else what the run reached (validation_tools.run_status)."""
    run = document.get("run", {})
    if run.get("complete", True):
        return ""
    return (f"**Partial run**: the run stopped at t = {fmt(run.get('reached_time_s'))} s of "
            f"{fmt(run.get('end_time_s'))} s (no completed run stage). The quantities below are "
            f"measured on what it wrote; those of the rest of the event are missing.")


def case_section(name, outcome):
    lines = [f"## {name}", ""]
    for other in outcome.get("others_not_run", []):
        lines += [f"Resolution `{other.split(':', 1)[0]}` not run:{other.split(':', 1)[1]}", ""]
    if "not_run" in outcome:
        return lines + [f"**Not run** (resolution `{outcome.get('resolution')}`): {outcome['not_run']}", ""]
    document = outcome.get("document")
    if document is None:
        lines += [f"**Did not complete** (`make -C cases/{name} validate` exit {outcome['status']}). "
                  f"Last lines of `{os.path.relpath(outcome['log'], ROOT)}`:", "", "```"]
        lines += outcome["tail"] + ["```", ""]
        return lines
    resources = document.get("resources", {})
    facts = [f"resolution `{document.get('resolution')}`"]
    if document.get("mesh_size_m") is not None:
        facts.append(f"mesh size {fmt(document['mesh_size_m'])} m")
    if document.get("end_time_s") is not None:
        facts.append(f"simulated {fmt(document['end_time_s'])} s in {document.get('steps', '?')} steps")
    for stage in ("prep", "run", "post"):
        r = resources.get(stage)
        if r and r.get("wall_seconds") is not None:
            facts.append(f"{stage} {r['wall_seconds']:.0f} s wall, {r['peak_memory_mb']:.0f} MB peak"
                         + (f", {r['cpu_percent']} % CPU" if r.get("cpu_percent") is not None else "")
                         + (f" (`{r['command']}`)" if r.get("command") else ""))
    lines += ["; ".join(facts) + f". Reference: {document.get('reference', '')}.", ""]
    if partial_note(document):
        lines += [partial_note(document) + (f" ({outcome['stopped']})" if outcome.get("stopped") else ""), ""]
    lines += ["| quantity | ours | reference | error | tolerance | unit | pass |", "|---|---|---|---|---|---|---|"]
    for q in document["quantities"]:
        verdict = "pass" if q["pass"] else "**FAIL**"
        note = f" ({q['note']})" if q.get("note") else ""
        lines.append(f"| {fmt(q['quantity'])}{fmt(note) if note else ''} | {fmt(q['ours'])} | {fmt(q['reference'])} | "
                     f"{fmt(q['error'])} | {fmt(q['tolerance'])} | {fmt(q['unit'])} | {verdict} |")
    lines.append("")
    for link in copy_plots(name, document):
        lines += [f"![{name}: {os.path.basename(link)}]({link})", ""]
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--slidewave", help="the slidewave executable passed to the case Makefiles")
    parser.add_argument("--res", help="resolution passed as RES= (default: each case's own)")
    parser.add_argument("--case", action="append", help="only these cases (repeatable)")
    parser.add_argument("--no-run", action="store_true", help="aggregate existing out/validation.json only")
    parser.add_argument("--force", action="store_true", help="run resolutions declared unable to finish (NOT_RUN_<res>)")
    parser.add_argument("--timeout", type=float, default=3600.0,
                        help="wall seconds after which a case is stopped and reported as not finished (default 3600)")
    args = parser.parse_args()

    names, others = (args.case, []) if args.case else cases_with_validate()
    outcomes = {}
    for name in names:
        json_path = os.path.join(CASES, name, "out", "validation.json")
        outcome = {"status": 0, "log": os.path.join(LOGS, name + ".log"), "tail": []}
        folder, reason, others_not_run = validate_plan(name, args.slidewave, args.res)
        outcome["others_not_run"] = others_not_run
        if reason and not args.force and not args.no_run:
            outcome["not_run"] = reason
            outcome["resolution"] = folder
            outcomes[name] = outcome
            print(f"validate: {name}: not run ({folder}): {reason}", flush=True)
            continue
        started = 0.0
        if not args.no_run:
            outcome["status"], _, outcome["log"], started = run_case(name, args.slidewave, args.res, args.timeout)
        if outcome["status"] == "timeout":
            # What the stopped run wrote is still measured, as a partial result.
            stopped = f"stopped after {args.timeout:g} s of wall time (--timeout)"
            partial = subprocess.run(["make", "-s", "--no-print-directory", *make_args(name, args.slidewave, args.res),
                                      "validate-partial"], capture_output=True, text=True)
            if folder is None or partial.returncode != 0 or not os.path.isfile(json_path) \
                    or os.path.getmtime(json_path) < started - 1.0:
                outcome["not_run"] = f"{stopped}, at t = {reached_time(name, folder) or 0:g} s of the event"
                outcome["resolution"] = folder
                outcomes[name] = outcome
                continue
            outcome["status"] = 0
            outcome["stopped"] = stopped
        if args.no_run and not os.path.isfile(json_path) and not os.path.isfile(outcome["log"]):
            outcome["not_run"] = "no out/validation.json: the case has not been run in this checkout"
            outcome["resolution"] = folder
            outcomes[name] = outcome
            continue
        fresh = os.path.isfile(json_path) and os.path.getmtime(json_path) >= started - 1.0
        if outcome["status"] == 0 and fresh:
            with open(json_path, encoding="utf-8") as f:
                outcome["document"] = json.load(f)
        else:
            if outcome["status"] == 0:
                outcome["status"] = "no fresh out/validation.json"
            if os.path.isfile(outcome["log"]):
                with open(outcome["log"], encoding="utf-8", errors="replace") as f:
                    # Paths relative to the repository: the report is committed (no machine paths).
                    outcome["tail"] = [line.rstrip("\n").replace(ROOT + "/", "").replace(ROOT, ".")
                                       for line in f.readlines()[-15:]]
        outcomes[name] = outcome

    provenance = source_and_build(args.slidewave)
    if args.no_run:
        provenance += (" Aggregated with --no-run: each case's numbers come from the executable its "
                       "own `make validate` last used.")
    lines = ["# Validation", "",
             "<!-- GENERATED by scripts/validation_report.py (`make validate`): do not edit by hand. -->", "",
             "Every case of `cases/` with a `validate` target, run at its CI or medium resolution by "
             "`make validate` (contract: `cases/README.md`). Each number below is computed by the "
             "case's own script from its `run/` and `out/` files; the references and tolerances are "
             "stated in the case's README.", "", provenance, "",
             "| case | resolution | quantities passing | run wall time | run peak memory |", "|---|---|---|---|---|"]
    all_good = True
    for name, outcome in outcomes.items():
        document = outcome.get("document")
        if "not_run" in outcome:
            all_good = False
            lines.append(f"| {name} | {outcome.get('resolution') or '--'} | not run | -- | -- |")
            continue
        if document is None:
            all_good = False
            lines.append(f"| {name} | -- | did not complete | -- | -- |")
            continue
        passed = sum(1 for q in document["quantities"] if q["pass"])
        all_good &= passed == len(document["quantities"]) and not partial_note(document)
        run = document.get("resources", {}).get("run", {})
        wall = f"{run['wall_seconds']:.0f} s" if run.get("wall_seconds") is not None else "--"
        memory = f"{run['peak_memory_mb']:.0f} MB" if run.get("peak_memory_mb") is not None else "--"
        lines.append(f"| {name} | {document.get('resolution')} | {passed} / {len(document['quantities'])}"
                     f"{' (partial run)' if partial_note(document) else ''} | {wall} | {memory} |")
    lines.append("")
    if others:
        lines += ["Cases without a `validate` target writing `out/validation.json` (not run): "
                  + ", ".join(f"`{n}`" for n in others) + ".", ""]
    for name, outcome in outcomes.items():
        lines += case_section(name, outcome)

    os.makedirs(DOCS, exist_ok=True)
    target = os.path.join(DOCS, "validation.md")
    with open(target + ".partial", "w", encoding="utf-8") as f:
        f.write("\n".join(lines).rstrip("\n") + "\n")
    os.replace(target + ".partial", target)
    print(f"validate: wrote {os.path.relpath(target, ROOT)}" + ("" if all_good else " (some cases or quantities fail)"))
    return 0 if all_good else 1


if __name__ == "__main__":
    sys.exit(main())
