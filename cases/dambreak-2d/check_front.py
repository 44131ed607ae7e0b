#!/usr/bin/env python3
"""Surge front and water volume of a dam-break run against Martin & Moyce (1952).

Reads run/monitors.h5 (columns time, extent.x_max, volume.water) with h5dump, compares
Z = x_front / a with both digitized series of data/experiments/martin_moyce_1952_pysph.csv
for T = t sqrt(2 g / a) in [0.8, 3], and the volume with the initial column a x 2a.
Prints one line per data point and a summary; exits 1 if an acceptance bound is exceeded
(front within 10% of both series, volume change below 2% while T < 3).
Usage: check_front.py RUN_DIR [a] [--front-tolerance 0.10] [--volume-tolerance 0.02]
"""
import argparse
import csv
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "..", "data", "experiments", "martin_moyce_1952_pysph.csv")


def column(h5, name):
    text = subprocess.run(["h5dump", "-y", "-w", "0", "-d", "/" + name, h5], check=True, capture_output=True,
                          text=True).stdout
    start = text.index("DATA {") + 6  # the dataset's values come before its attributes
    body = text[start:text.index("}", start)]
    return [float(v) for v in body.replace(",", " ").split()]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run_dir")
    parser.add_argument("a", nargs="?", type=float, default=0.05715)
    parser.add_argument("--front-tolerance", type=float, default=0.10)
    parser.add_argument("--volume-tolerance", type=float, default=0.02)
    args = parser.parse_args()
    h5 = os.path.join(args.run_dir, "monitors.h5")
    t = column(h5, "time")
    x = column(h5, "extent.x_max")
    v = column(h5, "volume.water")
    a = args.a
    scale = math.sqrt(2 * 9.81 / a)
    T = [ti * scale for ti in t]
    Z = [xi / a for xi in x]
    v0 = a * 2 * a
    worst_front = 0.0
    with open(DATA) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))][1:]
    for series, Te, Ze in ((r[0], float(r[1]), float(r[2])) for r in rows):
        if Te < 0.8 or Te > 3.0:
            continue
        k = next(i for i in range(1, len(T)) if T[i] >= Te)
        s = (Te - T[k - 1]) / (T[k] - T[k - 1])
        Zs = Z[k - 1] + s * (Z[k] - Z[k - 1])
        error = (Zs - Ze) / Ze
        worst_front = max(worst_front, abs(error))
        print(f"{series} T {Te:.3f} Z exp {Ze:.3f} sim {Zs:.3f} error {100 * error:+.1f}%")
    volume_change = max(abs(vi - v0) / v0 for vi, Ti in zip(v, T) if Ti <= 3.0)
    print(f"max front error {100 * worst_front:.1f}% (bound {100 * args.front_tolerance:.0f}%), "
          f"max volume change for T <= 3: {100 * volume_change:.2f}% (bound {100 * args.volume_tolerance:.0f}%)")
    return 0 if worst_front <= args.front_tolerance and volume_change <= args.volume_tolerance else 1


if __name__ == "__main__":
    sys.exit(main())
