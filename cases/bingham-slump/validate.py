#!/usr/bin/python3
"""Bingham slump: measures RES/slump, writes out/validation.json.

    validate.py RES_DIR OUT_JSON

- the runout: the front (largest x of the mud nodes in elements; the wall is at x = 0) at the
  end of the run, against the lubrication limit L = (9 rho g A^2 / (8 tau0))^(1/3) of
  data/experiments/analytic_benchmarks.md, within 10% (issue 4);
  The note gives the limit for the run's final area too: while the remesher adds volume,
  a runout near L for A means a runout short of L for the mud the run ends with;
- that the front has stopped: its speed over the last 20% of the run, below 1 mm/s;
- the height at the wall against sqrt(2 tau0 L / (rho g)) (reported, 25%: the lubrication
  shape is least accurate at the wall, where the flow was deepest);
- the mud's volume within 2%.
RES=ci: 8 elements across the column (h = 1.25 cm, 3 elements through the final 3.9 cm
deposit), the same 10 s: runout within 15%, the front position is quantized by the element size.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import lab_tools as lt  # noqa: E402

vt = lt.vt
RHO, TAU0, A = 1000.0, 20.0, 0.1 * 0.1
L_REF = (9 * RHO * lt.G * A ** 2 / (8 * TAU0)) ** (1.0 / 3.0)
H_WALL = np.sqrt(2 * TAU0 * L_REF / (RHO * lt.G))


def main():
    res_dir, out = sys.argv[1], sys.argv[2]
    res = lt.resolution_of(res_dir)
    tol = 0.15 if res == "ci" else 0.10
    folder = os.path.join(res_dir, "slump")
    snaps = lt.snapshots(folder)
    t = np.array([s.time for s in snaps])
    front = np.array([s.x[s.material_nodes("mud"), 0].max() for s in snaps])
    last = snaps[-1]
    nodes = last.material_nodes("mud")
    near_wall = nodes & (last.x[:, 0] < 0.02)
    height = float(last.x[near_wall, 1].max()) if near_wall.any() else None
    late = t >= 0.8 * t[-1]
    speed = float((front[late][-1] - front[late][0]) / (t[late][-1] - t[late][0]))
    area_end = last.volume("mud")
    l_end = (9 * RHO * lt.G * area_end ** 2 / (8 * TAU0)) ** (1.0 / 3.0)
    q = [vt.near("final runout (front from the wall)", float(front[-1]), L_REF, tol * L_REF, "m",
                 f"lubrication limit (9 rho g A^2 / (8 tau0))^(1/3) = {L_REF:.4f}",
                 f"t = {t[-1]:.2f} s; tolerance {100 * tol:.0f}%; with the run's final area {area_end:.5f} m2 "
                 f"(not A) the limit would be {l_end:.4f} m"),
         vt.at_most("front speed over the last 20% of the run", abs(speed), 1e-3, "m s-1", "stopped", ""),
         vt.near("final height at the wall (x < 2 cm)", height, H_WALL, 0.25 * H_WALL, "m",
                 f"sqrt(2 tau0 L / (rho g)) = {H_WALL:.4f}", "lubrication shape, least accurate at the wall")]
    q += lt.volume_quantities(lt.monitors(folder), ["mud"], {"mud": A})
    lt.write_csv(os.path.join(os.path.dirname(os.path.abspath(out)), "slump_front.csv"), ["time_s", "front_m"],
                 list(zip(t, front)))
    vt.write_validation(out, "bingham-slump", res, q, reference="lubrication limit, data/experiments/analytic_benchmarks.md",
                        resources=lt.load_resources([folder]), end_time_s=float(t[-1]))


if __name__ == "__main__":
    main()
