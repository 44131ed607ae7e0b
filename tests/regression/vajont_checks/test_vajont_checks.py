#!/usr/bin/python3
"""cases/vajont/validate.py's checks on synthetic snapshots (no simulation).

The "lake at rest while the rock is still" row must read the water before the slide starts,
never the wave's sloshing after the slide has stopped (that counted a stopped slide's wave as a
lake moving on its own). The first overtopping is the first water above the crest at section B
between the dam's ends (the paper's Fig. 20a), not only a water node caught inside the dam's
plan, a band narrower than half a demo element, or past it (that read 20.1 s on the demo where
the water stood above the crest at B from 14 s on)."""
import argparse
import importlib.util
import sys

import numpy as np


def load_validate(path):
    spec = importlib.util.spec_from_file_location("vajont_validate", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def snapshot(time, rock_p90, water_p90):
    return {"time": time, "rock_p90": rock_p90, "water_p90": water_p90}


def water(time, *nodes):
    return {"time": time, "water_xyz": np.array(nodes, float).reshape(-1, 3)}


def overtopping_failures(validate):
    """A dam 20 m thick from y = -90 to 90 m, crest 725 m, its upstream face on section B (x = 0)."""
    dam = [[-20.0, -90.0], [0.0, -90.0], [0.0, 90.0], [-20.0, 90.0]]
    line_b, half_width, crest, origin = [[0.0, -1500.0], [0.0, 1500.0]], 30.0, 725.0, [0.0, 0.0]
    failures = []

    def first(snaps):
        return validate.first_overtopping(snaps, origin, dam, crest, line_b, half_width)

    lake = (25.0, -55.0, 700.0)
    # Above the crest but not at the dam: on the flank beyond its end, 100 m upstream, below it.
    elsewhere = [water(1.0, lake, (10.0, 200.0, 760.0), (100.0, 0.0, 740.0), (10.0, 0.0, 724.0))]
    if first(elsewhere) is not None:
        failures.append(f"water above the crest away from the dam counted as overtopping at {first(elsewhere)} s")
    at_the_face = elsewhere + [water(2.0, lake, (20.0, -50.0, 730.0))]
    if first(at_the_face) != 2.0:
        failures.append(f"water 20 m upstream of the face, 5 m above the crest: expected 2.0 s, got {first(at_the_face)}")
    if validate.first_overtopping(at_the_face, origin, dam, crest) is not None:
        failures.append("without the section line, water outside the dam's plan should not count")
    over_and_past = [water(1.0, lake), water(2.0, lake, (-10.0, 0.0, 726.0)), water(3.0, lake, (-50.0, 0.0, 500.0))]
    if first(over_and_past) != 2.0 or first(over_and_past[:1] + over_and_past[2:]) != 3.0:
        failures.append("water over the dam's plan above the crest, or past the dam, must count")
    return failures


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--validate", required=True, help="cases/vajont/validate.py")
    validate = load_validate(parser.parse_args().validate)
    still, moving = 0.1 * validate.STILL_ROCK, 10.0 * validate.STILL_ROCK
    lake_noise, wave = 0.2 * validate.STILL_WATER, 30.0 * validate.STILL_WATER
    # At rest at t = 0 (not counted), two quiet snapshots, the slide, then the slide stopped
    # while its wave is still running.
    snaps = [snapshot(0.0, 0.0, 0.0), snapshot(1.0, still, lake_noise), snapshot(2.0, still, lake_noise),
             snapshot(3.0, moving, wave), snapshot(40.0, still, wave), snapshot(50.0, still, wave)]
    speeds = validate.water_speeds_before_the_slide(snaps)
    failures = []
    if speeds != [lake_noise, lake_noise]:
        failures.append(f"before the slide: expected the two quiet snapshots, got {speeds}")
    # A slide that moves from the first snapshot on leaves nothing to check here (the caller
    # then looks at the water far from the rock).
    from_the_start = [snapshot(0.0, 0.0, 0.0), snapshot(1.0, moving, wave), snapshot(2.0, still, wave)]
    if validate.water_speeds_before_the_slide(from_the_start):
        failures.append("a slide moving from the first snapshot on: expected no snapshot before it")
    failures += overtopping_failures(validate)
    for failure in failures:
        print("FAIL:", failure)
    print("ok" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
