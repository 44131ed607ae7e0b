#!/usr/bin/python3
"""`make validate`: run every case's `validate` target and write docs/validation.md.

    validation_report.py [--slidewave EXE] [--res RES] [--case NAME ...] [--no-run]
                         [--force] [--timeout SECONDS] [--threads N] [--root DIR]

A case takes part when its Makefile has a `validate` target (cases/README.md is the
contract): this script runs `make -C cases/NAME validate SLIDEWAVE=EXE [RES=RES]` (its
default resolution: the CI or medium one), then reads cases/NAME/out/validation.json and
writes one table per case (quantity, ours, reference, error, tolerance, pass/fail) with the
case's plots, copied to docs/validation/. A case whose make fails is reported with the tail of
its log (build/validation/NAME.log) instead of a table: a stale validation.json from an earlier
run is never shown as current.

The report always lists every case. --case runs only the cases named; the others, like every
case with --no-run, are aggregated from what their last make left: the outcome this script
recorded (build/validation/NAME.outcome.json: a failed or stopped make stays failed), else
their out/validation.json (a case made by hand in its folder), else "not run".

Which code made each case's numbers: every time this script sees an executable it records
which commit the checkout was at (build/validation/builds.json, keyed by the executable's path
and modification time; `make validate` builds it just before, so that is the commit it was
built from). A case's runs are traced to the build that their prep stage used (the newest
build older than the stage's stamp), so a report aggregated from runs of different builds says
so, case by case, and a case run before the current build is marked as such.

A resolution that its case's Makefile declares unable to finish here yet (NOT_RUN_<res>,
cases/pipeline.mk) is reported as "not run" with that reason, unless --force. A case still
running after --timeout seconds is stopped and reported with the simulated time it reached.

docs/validation.md is generated: never edit it by hand; re-run `make validate`. It holds no
dates: the same results give the same file (and the same docs/validation/ plots; plots no
case lists any more are removed).
Exit status 1 when a case did not complete or a quantity failed, after writing the report.
"""
import argparse
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import time


class Repo:
    """The folders the report reads and writes, under one repository root."""

    def __init__(self, root):
        self.root = os.path.abspath(root)
        self.cases = os.path.join(self.root, "cases")
        self.docs = os.path.join(self.root, "docs")
        self.logs = os.path.join(self.root, "build", "validation")

    def rel(self, path):
        """A path as the committed report may show it: relative to the repository."""
        path = os.path.abspath(path)
        return os.path.relpath(path, self.root) if path.startswith(self.root + os.sep) else os.path.basename(path)

    def portable(self, text):
        """Log text with the repository's absolute paths made relative (no machine paths)."""
        return text.replace(self.root + "/", "").replace(self.root, ".")


def write_json_atomically(path, document):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path + ".partial", "w", encoding="utf-8") as f:
        json.dump(document, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(path + ".partial", path)


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def takes_part(folder):
    """A case follows the contract when its Makefile (or ../pipeline.mk it includes) writes
    out/validation.json from a `validate` target. Some cases use `validate` for
    `slidewave validate` only: they are listed as not taking part, not run."""
    with open(os.path.join(folder, "Makefile"), encoding="utf-8") as f:
        text = f.read()
    return ("include ../pipeline.mk" in text or "include ../lab.mk" in text
            or ("validate:" in text and "out/validation.json" in text))


def cases_with_validate(repo):
    found, other = [], []
    for name in sorted(os.listdir(repo.cases)):
        folder = os.path.join(repo.cases, name)
        if os.path.isfile(os.path.join(folder, "Makefile")):
            (found if takes_part(folder) else other).append(name)
    return found, other


def make_args(repo, name, args):
    result = ["-C", os.path.join(repo.cases, name)]
    if args.slidewave:
        result.append(f"SLIDEWAVE={args.slidewave}")
    if args.res:
        result.append(f"RES={args.res}")
    if args.threads:
        result.append(f"THREADS={args.threads}")  # cases/pipeline.mk and cases/lab.mk
    return result


def validate_plan(repo, name, args):
    """(resolution folder, reason not to run it, ["res: reason" of the other resolutions not
    run]) from the case's Makefile (cases/pipeline.mk, cases/lab.mk); (None, "", []) for other
    rules."""
    result = subprocess.run(["make", "-s", "--no-print-directory", *make_args(repo, name, args), "validate-plan"],
                            capture_output=True, text=True)
    if result.returncode != 0:
        return None, "", []
    lines = result.stdout.splitlines() + ["", ""]
    folder = os.path.normpath(lines[0].strip()) if lines[0].strip() else None
    return folder, lines[1].strip(), [line.strip() for line in lines[2:] if line.strip()]


def run_folders(repo, name, folder):
    """The folders holding one run each (logs/, run/): the resolution folder of a pipeline case,
    its RUN/ subfolders for a lab case (cases/lab.mk)."""
    base = os.path.join(repo.cases, name, folder or ".")
    if os.path.isdir(os.path.join(base, "logs")) or os.path.isdir(os.path.join(base, "run")):
        return [base]
    return sorted(os.path.dirname(d) for d in glob.glob(os.path.join(base, "*", "case.toml")))


def reached_time(repo, name, folder):
    """Last simulated time over the case's run/monitors.h5 files (None when unreadable)."""
    times = []
    for run in run_folders(repo, name, folder):
        try:
            import h5py
            with h5py.File(os.path.join(run, "run", "monitors.h5"), "r") as f:
                if len(f["time"]):
                    times.append(float(f["time"][-1]))
        except (OSError, KeyError, ImportError):
            pass
    return min(times) if times else None


def run_case(repo, name, args):
    os.makedirs(repo.logs, exist_ok=True)
    command = ["make", "--no-print-directory", *make_args(repo, name, args), "validate"]
    log_path = os.path.join(repo.logs, name + ".log")
    started = time.time()
    print(f"validate: {name}: make {' '.join(command[2:])} (log: {repo.rel(log_path)})", flush=True)
    with open(log_path, "w", encoding="utf-8") as log:
        # Its own process group, so that a timeout stops make and the stage it runs.
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            status = process.wait(timeout=args.timeout)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGTERM)
            process.wait()
            status = "timeout"
    return status, log_path, started


def git_output(repo, *command):
    try:
        return subprocess.run(["git", "-C", repo.root, *command], capture_output=True, text=True,
                              timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


# What the executable is not built from: a build is named by the newest commit changing the
# rest, so that it keeps its name when commits of the report or of a case's script are added
# or rebased on top.
NOT_EXECUTABLE_SOURCE = (":!docs", ":!cases", ":!scripts", ":!tests", ":!bench", ":!data", ":!*.md",
                         ":!Makefile", ":!.gitignore")


def source_commit(repo, pathspec=()):
    """The checkout's commit (with a pathspec: the newest commit changing those paths), marked
    when tracked files there differ from it."""
    if any(not p.startswith(":!docs/validation") for p in pathspec):
        commit = git_output(repo, "rev-list", "-1", "--abbrev-commit", "HEAD", "--", ".", *pathspec)
    else:
        commit = git_output(repo, "rev-parse", "--short", "HEAD")
    dirty = git_output(repo, "status", "--porcelain", "--untracked-files=no", "--", ".", *pathspec)
    return (commit or "unknown") + (" with uncommitted changes" if dirty else "")


def executable_version(slidewave):
    try:
        text = subprocess.run([slidewave, "--version"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return ""
    return text.splitlines()[0].strip() if text.strip() else ""


def build_key(path):
    return f"{os.path.realpath(path)}@{os.stat(path).st_mtime_ns}"


def record_build(repo, slidewave, commit):
    """Remember that the executable as it is now was built from `commit` (the first commit it is
    seen at: `make validate` builds it from the checkout just before calling this script)."""
    builds_path = os.path.join(repo.logs, "builds.json")
    builds = read_json(builds_path) or {}
    if slidewave and os.path.isfile(slidewave) and build_key(slidewave) not in builds:
        builds[build_key(slidewave)] = commit
        write_json_atomically(builds_path, builds)
    return builds


def timed_executable(time_log):
    """The executable of a stage's /usr/bin/time -v log (the word after `nice -n N`, if any)."""
    try:
        with open(time_log, encoding="utf-8", errors="replace") as f:
            for line in f:
                if "Command being timed:" in line:
                    words = line.split('"', 1)[1].rstrip().rstrip('"').split()
                    while words and (words[0] == "nice" or words[0].startswith("-") or words[0].isdigit()):
                        words = words[1:]
                    return words[0] if words else None
    except OSError:
        pass
    return None


def build_of_run(builds, time_log):
    """The commit of the build a stage ran with: the newest recorded build of its executable
    older than the stage's stamp (None when that build was never recorded)."""
    exe = timed_executable(time_log)
    if not exe:
        return None
    prefix = os.path.realpath(exe) + "@"
    stamp = os.stat(time_log).st_mtime_ns
    candidates = [(int(key[len(prefix):]), commit) for key, commit in builds.items()
                  if key.startswith(prefix) and int(key[len(prefix):]) <= stamp]
    return max(candidates)[1] if candidates else None


def case_builds(repo, name, folder, builds, slidewave):
    """(commits the case's runs were made with, whether a run predates the current build)."""
    commits, older = set(), False
    current = os.stat(slidewave).st_mtime_ns if slidewave and os.path.isfile(slidewave) else None
    results = os.path.join(repo.cases, name, "out", "validation.json")
    made = os.stat(results).st_mtime_ns if os.path.isfile(results) else None
    for run in run_folders(repo, name, folder):
        log = os.path.join(run, "logs", "prep.time")
        if not os.path.isfile(log):
            continue
        if made is not None and os.stat(log).st_mtime_ns > made:
            # Prepared again after these results were written (a make under way or failed since).
            commits.add("unknown: prepared again since")
            continue
        commits.add(build_of_run(builds, log) or "unknown")
        exe = timed_executable(log)
        if current is not None and exe and os.path.realpath(exe) == os.path.realpath(slidewave) \
                and os.stat(log).st_mtime_ns < current:
            older = True
    return sorted(commits), older


def fmt(value):
    if value is None:
        return "--"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return f"{value:.4g}"
    return str(value).replace("|", "\\|")


def copy_plots(repo, name, document):
    """(links to the plots copied into docs/validation/, plots the case lists but did not write)."""
    links, missing = [], []
    out_dir = os.path.join(repo.docs, "validation")
    for rel in document.get("plots", []):
        source = os.path.join(repo.cases, name, rel)
        if not os.path.isfile(source):
            missing.append(rel)
            continue
        os.makedirs(out_dir, exist_ok=True)
        target = f"{name}-{document.get('resolution', '')}-{os.path.basename(rel)}"
        shutil.copyfile(source, os.path.join(out_dir, target))
        links.append(f"validation/{target}")
    return links, missing


def remove_unlisted_plots(repo, links):
    """docs/validation/ holds exactly the plots of this report: same results, same files."""
    out_dir = os.path.join(repo.docs, "validation")
    keep = {os.path.basename(link) for link in links}
    for path in glob.glob(os.path.join(out_dir, "*")):
        if os.path.isfile(path) and os.path.basename(path) not in keep:
            os.remove(path)


def partial_note(document):
    """'' for a finished run; else what the run reached (validation_tools.run_status)."""
    run = document.get("run", {})
    if run.get("complete", True):
        return ""
    return (f"**Partial run**: the run stopped at t = {fmt(run.get('reached_time_s'))} s of "
            f"{fmt(run.get('end_time_s'))} s (no completed run stage). The quantities below are "
            f"measured on what it wrote; those of the rest of the event are missing.")


def stage_table(resources):
    """[(run name or '', stage, figures)] of a document's resources: one run's
    {stage: figures} (cases/pipeline.mk) or {run: {stage: figures}} (cases/lab.mk)."""
    rows = []
    if any(stage in resources for stage in ("prep", "run", "post")):
        resources = {"": resources}
    for run_name, stages in resources.items():
        for stage in ("prep", "run", "post"):
            figures = (stages or {}).get(stage)
            if figures and figures.get("wall_seconds") is not None:
                rows.append((run_name, stage, figures))
    return rows


def run_totals(document):
    """(run wall time summed over the case's runs, largest run peak memory, runs) or Nones."""
    runs = [figures for _, stage, figures in stage_table(document.get("resources", {})) if stage == "run"]
    if not runs:
        return None, None, 0
    memory = [r["peak_memory_mb"] for r in runs if r.get("peak_memory_mb") is not None]
    return sum(r["wall_seconds"] for r in runs), max(memory) if memory else None, len(runs)


def describe_stage(run_name, stage, figures):
    text = f"{run_name + ' ' if run_name else ''}{stage} {figures['wall_seconds']:.0f} s wall"
    if figures.get("peak_memory_mb") is not None:
        text += f", {figures['peak_memory_mb']:.0f} MB peak"
    if figures.get("cpu_percent") is not None:
        text += f", {figures['cpu_percent']} % CPU"
    if figures.get("partial"):
        text += f", partial run: {figures['pieces']} piece{'s' if figures['pieces'] != 1 else ''} summed"
    return text + (f" (`{figures['command']}`)" if figures.get("command") else "")


def built_from(outcome, build):
    """'' when the case ran with the current build; else which one."""
    commits = outcome.get("built_from", [])
    notes = []
    if commits and commits != [build]:
        notes.append("run with the executable built from " + ", ".join(f"`{c}`" for c in commits))
    if outcome.get("older_build"):
        notes.append("the executable was rebuilt after this run")
    return "; ".join(notes)


def case_section(repo, name, outcome, build, links):
    lines = [f"## {name}", ""]
    for other in outcome.get("others_not_run", []):
        lines += [f"Resolution `{other.split(':', 1)[0]}` not run:{other.split(':', 1)[1]}", ""]
    if "not_run" in outcome:
        return lines + [f"**Not run** (resolution `{outcome.get('resolution')}`): {outcome['not_run']}", ""]
    document = outcome.get("document")
    if document is None:
        lines += [f"**Did not complete** (`make -C cases/{name} validate` exit {outcome['status']}). "
                  f"Last lines of `{repo.rel(outcome['log'])}`:", "", "```"]
        lines += outcome["tail"] + ["```", ""]
        return lines
    facts = [f"resolution `{document.get('resolution')}`"]
    if document.get("mesh_size_m") is not None:
        facts.append(f"mesh size {fmt(document['mesh_size_m'])} m")
    if document.get("end_time_s") is not None:
        steps = f" in {document['steps']} steps" if document.get("steps") is not None else ""
        facts.append(f"simulated {fmt(document['end_time_s'])} s{steps}")
    facts += [describe_stage(*row) for row in stage_table(document.get("resources", {}))]
    lines += ["; ".join(facts) + f". Reference: {document.get('reference', '')}.", ""]
    note = built_from(outcome, build)
    if note:
        lines += [note[0].upper() + note[1:] + ".", ""]
    if partial_note(document):
        lines += [partial_note(document) + (f" ({outcome['stopped']})" if outcome.get("stopped") else ""), ""]
    lines += ["| quantity | ours | reference | error | tolerance | unit | pass |", "|---|---|---|---|---|---|---|"]
    for q in document["quantities"]:
        verdict = "pass" if q["pass"] else "**FAIL**"
        note = f" ({q['note']})" if q.get("note") else ""
        lines.append(f"| {fmt(q['quantity'])}{fmt(note) if note else ''} | {fmt(q['ours'])} | {fmt(q['reference'])} | "
                     f"{fmt(q['error'])} | {fmt(q['tolerance'])} | {fmt(q['unit'])} | {verdict} |")
    lines.append("")
    case_links, missing = copy_plots(repo, name, document)
    links += case_links
    for link in case_links:
        lines += [f"![{name}: {os.path.basename(link)}]({link})", ""]
    for rel in missing:
        lines += [f"Plot listed by the case but not written: `{rel}`.", ""]
    return lines


def log_tail(repo, log_path):
    if not os.path.isfile(log_path):
        return []
    with open(log_path, encoding="utf-8", errors="replace") as f:
        return [repo.portable(line.rstrip("\n")) for line in f.readlines()[-15:]]


def read_document(json_path, since):
    """The case's out/validation.json when written at or after `since` (a fresh one), else None."""
    if os.path.isfile(json_path) and os.path.getmtime(json_path) >= since - 1.0:
        return read_json(json_path)
    return None


def run_and_measure(repo, name, args, outcome, folder):
    """Runs the case's make and fills outcome with its status and document (or log tail)."""
    json_path = os.path.join(repo.cases, name, "out", "validation.json")
    outcome["status"], outcome["log"], outcome["started"] = run_case(repo, name, args)
    if outcome["status"] == "timeout":
        # What the stopped run wrote is still measured, as a partial result.
        stopped = f"stopped after {args.timeout:g} s of wall time (--timeout)"
        partial = subprocess.run(["make", "-s", "--no-print-directory", *make_args(repo, name, args),
                                  "validate-partial"], capture_output=True, text=True)
        if folder is None or partial.returncode != 0 or read_document(json_path, outcome["started"]) is None:
            outcome["not_run"] = f"{stopped}, at t = {reached_time(repo, name, folder) or 0:g} s of the event"
            return
        outcome["status"] = 0
        outcome["stopped"] = stopped
    if outcome["status"] == 0:
        outcome["document"] = read_document(json_path, outcome["started"])
        if outcome["document"] is None:
            outcome["status"] = "no fresh out/validation.json"
    if outcome.get("document") is None:
        outcome["tail"] = log_tail(repo, outcome["log"])


def aggregate(repo, name, outcome):
    """Fills outcome from what the case's last make left: the outcome this script recorded
    (with the document only if the make succeeded and the file is still the one it read), else
    an out/validation.json made by hand in the case folder, else nothing ("not run")."""
    json_path = os.path.join(repo.cases, name, "out", "validation.json")
    recorded = read_json(os.path.join(repo.logs, name + ".outcome.json"))
    if recorded is not None and (recorded.get("status") != 0 or "not_run" in recorded):
        keep = {k: v for k, v in recorded.items() if k in ("status", "tail", "not_run", "stopped", "started")}
        # A validation.json written after that make (by hand in the case folder) is newer news.
        if not os.path.isfile(json_path) or os.path.getmtime(json_path) < recorded["started"] - 1.0:
            outcome.update(keep)
            return
    if recorded is not None and recorded.get("stopped"):
        outcome["stopped"] = recorded["stopped"]
    if os.path.isfile(json_path):
        outcome["status"] = 0
        outcome["document"] = read_json(json_path)
        if outcome["document"] is None:
            outcome["status"] = "unreadable out/validation.json"
    else:
        outcome["not_run"] = "no out/validation.json: the case has not been run in this checkout"


def save_outcome(repo, name, outcome):
    write_json_atomically(os.path.join(repo.logs, name + ".outcome.json"),
                          {k: v for k, v in outcome.items() if k in ("status", "tail", "not_run", "stopped", "started")})


def summary_row(name, outcome):
    document = outcome.get("document")
    builds = ", ".join(outcome.get("built_from", [])) or "--"
    if outcome.get("older_build"):
        builds += " (older build)"
    if "not_run" in outcome:
        return False, f"| {name} | {outcome.get('resolution') or '--'} | not run | -- | -- | -- |"
    if document is None:
        return False, f"| {name} | -- | did not complete | -- | -- | {builds} |"
    passed = sum(1 for q in document["quantities"] if q["pass"])
    good = passed == len(document["quantities"]) and not partial_note(document)
    wall, memory, runs = run_totals(document)
    wall_text = "--" if wall is None else f"{wall:.0f} s" + (f" ({runs} runs)" if runs > 1 else "")
    memory_text = "--" if memory is None else f"{memory:.0f} MB"
    return good, (f"| {name} | {document.get('resolution')} | {passed} / {len(document['quantities'])}"
                  f"{' (partial run)' if partial_note(document) else ''} | {wall_text} | {memory_text} | {builds} |")


def make_outcome(repo, name, args, builds, aggregated=False):
    """One case's outcome: made now (its plan allowing), or read from what its last make left."""
    outcome = {"status": 0, "log": os.path.join(repo.logs, name + ".log"), "tail": []}
    folder, reason, outcome["others_not_run"] = validate_plan(repo, name, args)
    outcome["resolution"] = folder
    if aggregated:
        aggregate(repo, name, outcome)
        if "not_run" in outcome and reason and not args.force:
            outcome["not_run"] = reason
    elif reason and not args.force:
        outcome["not_run"] = reason
        print(f"validate: {name}: not run ({folder}): {reason}", flush=True)
        save_outcome(repo, name, dict(outcome, started=time.time()))
    else:
        run_and_measure(repo, name, args, outcome, folder)
        save_outcome(repo, name, outcome)
    if outcome.get("document") is not None:
        outcome["built_from"], outcome["older_build"] = case_builds(repo, name, folder, builds, args.slidewave)
    return outcome


def header(repo, args, commit, build):
    if args.slidewave and os.path.isfile(args.slidewave):
        executable = (f"`{repo.rel(args.slidewave)}` ({executable_version(args.slidewave) or 'no --version'}), "
                      + (f"built from commit `{build}`" if build else "a build this script did not see made"))
    else:
        executable = "not found"
    return ["# Validation", "",
            "<!-- GENERATED by scripts/validation_report.py (`make validate`): do not edit by hand. -->", "",
            "Every case of `cases/` with a `validate` target, run at its CI or medium resolution by "
            "`make validate` (contract: `cases/README.md`). Each number below is computed by the "
            "case's own script from its `run/` and `out/` files; the references and tolerances are "
            "stated in the case's README.", "",
            f"Generated from commit `{commit}`; executable: {executable}. A build is named by the newest "
            "commit changing the executable's source (all but docs/, cases/, scripts/, tests/, bench/, "
            "data/, the top-level Makefile); the column *built from* gives the build that made each case's runs (`unknown`: a "
            "build this script never saw). Run wall time is summed over a case's runs, peak memory is "
            "the largest.", ""]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--slidewave", help="the slidewave executable passed to the case Makefiles "
                                            "(default for --no-run: build/cli/slidewave)")
    parser.add_argument("--res", help="resolution passed as RES= (default: each case's own)")
    parser.add_argument("--case", action="append", help="run only these cases (repeatable); the others are aggregated")
    parser.add_argument("--no-run", action="store_true", help="aggregate existing results only")
    parser.add_argument("--force", action="store_true", help="run resolutions declared unable to finish (NOT_RUN_<res>)")
    parser.add_argument("--timeout", type=float, default=3600.0,
                        help="wall seconds after which a case is stopped and reported as not finished (default 3600)")
    parser.add_argument("--threads", type=int, help="worker threads of every run (RUN_FLAGS / THREADS)")
    parser.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."),
                        help="the repository (default: the one holding this script)")
    args = parser.parse_args()
    repo = Repo(args.root)
    if not args.slidewave and os.path.isfile(os.path.join(repo.root, "build", "cli", "slidewave")):
        args.slidewave = os.path.join(repo.root, "build", "cli", "slidewave")
    if args.slidewave:
        args.slidewave = os.path.abspath(args.slidewave)

    names, others = cases_with_validate(repo)
    unknown = [c for c in args.case or [] if c not in names]
    if unknown:
        print(f"validate: no case with a validate target: {', '.join(unknown)} (cases: {', '.join(names)})")
        return 3
    # The report's own outputs do not make the checkout "changed": regenerating it is not.
    commit = source_commit(repo, (":!docs/validation.md", ":!docs/validation"))
    # Only when running: then `make validate` has just built the executable from this checkout.
    builds = record_build(repo, None if args.no_run else args.slidewave, source_commit(repo, NOT_EXECUTABLE_SOURCE))
    has_executable = bool(args.slidewave) and os.path.isfile(args.slidewave)
    build = builds.get(build_key(args.slidewave)) if has_executable else None
    selected = [n for n in names if not args.no_run and (not args.case or n in args.case)]
    # The cases made first, then the others read: a case made by hand meanwhile is current.
    outcomes = {name: make_outcome(repo, name, args, builds) for name in selected}
    outcomes.update({name: make_outcome(repo, name, args, builds, aggregated=True)
                     for name in names if name not in selected})
    outcomes = {name: outcomes[name] for name in names}

    lines = header(repo, args, commit, build)
    lines += ["| case | resolution | quantities passing | run wall time | run peak memory | built from |",
              "|---|---|---|---|---|---|"]
    all_good = True
    for name, outcome in outcomes.items():
        good, row = summary_row(name, outcome)
        all_good &= good
        lines.append(row)
    lines.append("")
    if others:
        lines += ["Cases without a `validate` target writing `out/validation.json` (not run): "
                  + ", ".join(f"`{n}`" for n in others) + ".", ""]
    links = []
    for name, outcome in outcomes.items():
        lines += case_section(repo, name, outcome, build, links)
    remove_unlisted_plots(repo, links)

    os.makedirs(repo.docs, exist_ok=True)
    target = os.path.join(repo.docs, "validation.md")
    with open(target + ".partial", "w", encoding="utf-8") as f:
        f.write("\n".join(lines).rstrip("\n") + "\n")
    os.replace(target + ".partial", target)
    print(f"validate: wrote {repo.rel(target)}" + ("" if all_good else " (some cases or quantities fail)"))
    return 0 if all_good else 1


if __name__ == "__main__":
    sys.exit(main())
