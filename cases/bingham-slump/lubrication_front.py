#!/usr/bin/python3
"""Front of the one-sided Bingham slump over time in the lubrication (shallow) model.

    lubrication_front.py MU [TAU0]     # prints the front at 0.5 ... 40 s

Solves h_t + q_x = 0 with the Bingham flux of a shallow layer on a no-slip bed,
q = -(rho g h_x / (6 mu)) Y^2 (3 h - Y), Y = max(h - tau0 / (rho g |h_x|), 0) the height of
the yield surface (Liu & Mei 1989; the static end state is h = sqrt(2 tau0 (x_f - x) / (rho g)),
data/experiments/analytic_benchmarks.md), from the case's column (0.1 x 0.1 m against a
symmetry wall, q = 0 there), explicit finite volumes on 2.5 mm cells. Without inertia the
dynamics depend on t / mu only. It is the yardstick for how long the case must run to reach
its final runout: at mu = 5 Pa s the front is 14% short of L at 3 s, 10% at 5 s and 3.5% at
20 s (the PFEM run at mu = 5 Pa s is slower still: 0.311 m at 3 s and 0.338 m at 15 s at
RES=full, its volume kept; README.md).
"""
import sys

import numpy as np


def main():
    mu = float(sys.argv[1])
    tau0 = float(sys.argv[2]) if len(sys.argv) > 2 else 20.0
    rho, g, a, area = 1000.0, 9.81, 0.1, 0.01
    dx = 2.5e-3
    x = (np.arange(220) + 0.5) * dx
    h = np.where(x < a, area / a, 0.0)
    limit = (9 * rho * g * area ** 2 / (8 * tau0)) ** (1.0 / 3.0)
    t = 0.0
    for report in [0.5, 1, 2, 3, 5, 10, 20, 40]:
        while t < report - 1e-12:
            slope = np.diff(h) / dx
            face = 0.5 * (h[1:] + h[:-1])
            yielded = np.maximum(face - tau0 / (rho * g * np.maximum(np.abs(slope), 1e-12)), 0.0)
            q = np.concatenate([[0.0], -(rho * g * slope / (6 * mu)) * yielded ** 2 * (3 * face - yielded), [0.0]])
            dt = min(0.2 * dx * dx * 3 * mu / (rho * g * h.max() ** 3), report - t)
            h = np.maximum(h - dt * np.diff(q) / dx, 0.0)
            t += dt
        front = x[h > 1e-4].max() + dx / 2
        print(f"mu {mu:g} Pa s  t {t:5.1f} s  front {front:.4f} m  ({100 * (front / limit - 1):+.1f}% of L = {limit:.4f} m)")


if __name__ == "__main__":
    main()
