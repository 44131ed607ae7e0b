#!/usr/bin/python3
"""Where the Vajont run's water and rock volume goes, per window of time (README, "Session 8").

    volume_audit.py RES [window_s]      e.g. volume_audit.py demo 10

From RES/run/monitors.h5 (one row per step; the remesh at the start of the step): for water and
rock, over the initial volume V_0 (the t = 0 row), in %:
  steps       the steps' own change: the row's change minus the remesh's rebuild_volume.* and
              correction_volume.*, plus what left the domain (escaped_volume.*). It holds the
              scheme's step, the driver's wall-contact pass after it, the terrain lift before
              the remesh and the escaped elements' volume beyond their nodes' share;
  rebuild     the new Delaunay mesh and alpha shape of the moved nodes against the step's elements;
  correction  the remesher's volume correction (with volume_reference = "initial": towards V_0
              minus what escaped);
  escaped     the escaped nodes' share.
A negative `steps` with a positive `rebuild` is volume the remesh gives back where the nodes are;
a `correction` of the opposite sign to `steps + rebuild` is given back or taken as a uniform
offset of the free surface.
"""
import sys

import h5py
import numpy as np


def audit(monitors, window):
    with h5py.File(monitors, "r") as f:
        t = f["time"][:]
        for material in ("water", "rock"):
            if f"volume.{material}" not in f:
                continue
            v = f[f"volume.{material}"][:]
            rebuild = f[f"rebuild_volume.{material}"][1:]
            correction = f[f"correction_volume.{material}"][1:]
            escaped = np.diff(f[f"escaped_volume.{material}"][:])
            steps = np.diff(v) - rebuild - correction + escaped
            v0 = v[0]
            print(f"{material}: V_0 = {v0:.4g} m3; % of V_0: window_s steps rebuild correction escaped volume_at_end")
            rows = [(a, (t[1:] > a) & (t[1:] <= a + window + 1e-9)) for a in np.arange(0.0, t[-1], window)]
            for a, s in rows + [(None, np.ones(len(steps), bool))]:
                if not s.any():
                    continue
                label = f"{a:5.0f}-{a + window:<5.0f}" if a is not None else "run        "
                print(f"  {label} {100 * steps[s].sum() / v0:+8.2f} {100 * rebuild[s].sum() / v0:+8.2f} "
                      f"{100 * correction[s].sum() / v0:+8.2f} {100 * escaped[s].sum() / v0:+8.2f} "
                      f"{100 * (v[1:][s][-1] / v0 - 1):+8.2f}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    audit(f"{sys.argv[1]}/run/monitors.h5", float(sys.argv[2]) if len(sys.argv) > 2 else 10.0)
