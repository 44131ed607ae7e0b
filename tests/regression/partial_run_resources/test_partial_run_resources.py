#!/usr/bin/python3
"""The run figures validate.py reports for a run made in pieces (cases/vajont's run-partial:
run-partial.time, then run-partial-restart.time, run-partial-restart-2.time, ...): wall and CPU
time summed over the pieces, the largest peak memory, the number of pieces, marked partial;
and a finished run's logs/run.time taking precedence over them."""
import argparse
import os
import shutil
import sys

# One piece: (file name, wall clock as /usr/bin/time -v prints it, wall s, user s, system s, peak kB).
# The restarts are listed out of order and numbered past 9, so that sorting by name would fail.
PIECES = [("run-partial.time", "1:02:03.50", 3723.5, 3000.25, 20.0, 400 * 1024),
          ("run-partial-restart-10.time", "0:10.00", 10.0, 4.0, 1.0, 100 * 1024),
          ("run-partial-restart.time", "12:00.25", 720.25, 700.0, 5.5, 500 * 1024),
          ("run-partial-restart-2.time", "0:30.00", 30.0, 20.0, 0.5, 300 * 1024)]


def time_log(command, clock, user, system, rss_kb, cpu_percent):
    """A log in the layout of GNU time's -v (the lines validation_tools reads, and some it must skip)."""
    return (f'\tCommand being timed: "{command}"\n\tUser time (seconds): {user:.2f}\n'
            f"\tSystem time (seconds): {system:.2f}\n\tPercent of CPU this job got: {cpu_percent}%\n"
            f"\tElapsed (wall clock) time (h:mm:ss or m:ss): {clock}\n\tAverage shared text size (kbytes): 0\n"
            f"\tMaximum resident set size (kbytes): {rss_kb}\n\tAverage resident set size (kbytes): 0\n"
            "\tExit status: 0\n")


def write_pieces(log_dir, pieces):
    for name, clock, wall, user, system, rss in pieces:
        restart = " --restart" if "restart" in name else ""
        with open(os.path.join(log_dir, name), "w", encoding="utf-8") as f:
            f.write(time_log(f"/opt/x/slidewave run{restart} --end-time 30 medium/case.toml", clock, user, system, rss,
                             round(100 * (user + system) / wall)))


def check(failures, what, got, expected, tolerance=1e-9):
    ok = got == expected if not isinstance(expected, float) else (got is not None and abs(got - expected) <= tolerance)
    if not ok:
        failures.append(f"{what}: expected {expected!r}, got {got!r}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--scripts", required=True, help="the scripts/ folder")
    parser.add_argument("--work", required=True, help="a scratch folder (emptied)")
    args = parser.parse_args()
    sys.path.insert(0, args.scripts)
    import validation_tools as vt
    shutil.rmtree(args.work, ignore_errors=True)
    logs = os.path.join(args.work, "logs")
    os.makedirs(logs)
    failures = []

    check(failures, "no run log at all", vt.stage_resources(logs), {})
    write_pieces(logs, PIECES[:1])
    one = vt.stage_resources(logs).get("run", {})
    check(failures, "one piece: pieces", one.get("pieces"), 1)
    check(failures, "one piece: wall (1:02:03.50)", one.get("wall_seconds"), 3723.5)
    check(failures, "one piece: partial", one.get("partial"), True)

    write_pieces(logs, PIECES)
    with open(os.path.join(logs, "prep.time"), "w", encoding="utf-8") as f:
        f.write(time_log("/opt/x/slidewave prep medium/case.toml", "0:05.00", 4.0, 0.5, 200 * 1024, 90))
    resources = vt.stage_resources(logs)
    run = resources.get("run", {})
    wall = sum(p[2] for p in PIECES)
    cpu = sum(p[3] + p[4] for p in PIECES)
    check(failures, "pieces", run.get("pieces"), 4)
    check(failures, "summed wall time", run.get("wall_seconds"), wall)
    check(failures, "summed CPU time (user + system)", run.get("cpu_seconds"), cpu)
    check(failures, "CPU share of the sums", run.get("cpu_percent"), round(100 * cpu / wall))
    check(failures, "largest peak memory (MB)", run.get("peak_memory_mb"), 500.0)
    check(failures, "the first piece's command, no machine path", run.get("command"),
          "slidewave run --end-time 30 medium/case.toml")
    order = [os.path.basename(p) for p in vt.partial_run_logs(logs)]
    check(failures, "pieces in run order", order, ["run-partial.time", "run-partial-restart.time",
                                                   "run-partial-restart-2.time", "run-partial-restart-10.time"])
    check(failures, "prep is not partial", resources.get("prep", {}).get("partial"), None)
    text = vt.describe_resources(run)
    if "partial run, 4 pieces summed" not in text or f"{cpu:.1f} s CPU" not in text:
        failures.append(f"the table's line does not say partial, 4 pieces and the CPU time: {text!r}")

    # A finished run (the stage's completion stamp) is reported as it is, not the partial pieces.
    with open(os.path.join(logs, "run.time"), "w", encoding="utf-8") as f:
        f.write(time_log("/opt/x/slidewave run medium/case.toml", "2:00:00", 7000.0, 10.0, 450 * 1024, 97))
    full = vt.stage_resources(logs).get("run", {})
    check(failures, "finished run: wall of run.time", full.get("wall_seconds"), 7200.0)
    check(failures, "finished run: not partial", full.get("partial"), None)

    for failure in failures:
        print("FAIL:", failure)
    print("ok" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
