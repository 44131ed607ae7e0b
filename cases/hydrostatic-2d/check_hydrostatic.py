#!/usr/bin/env python3
"""Checks a hydrostatic-2d run (run/monitors.h5, read with h5dump):
pressure 2 cm above the floor within 1% of rho g (H - 0.02) at the end, the largest node
speed below 5 mm/s after 1 s, the water volume within 0.1% of its initial value over 2 s.
Exits 1 if a bound is exceeded. Usage: check_hydrostatic.py RUN_DIR"""
import subprocess
import sys


def column(h5, name):
    text = subprocess.run(["h5dump", "-y", "-w", "0", "-d", "/" + name, h5], check=True, capture_output=True,
                          text=True).stdout
    start = text.index("DATA {") + 6
    return [float(v) for v in text[start:text.index("}", start)].replace(",", " ").split()]


def main():
    h5 = sys.argv[1] + "/monitors.h5"
    t = column(h5, "time")
    p = column(h5, "probe.bottom.pressure")
    speed = column(h5, "max_speed")
    volume = column(h5, "volume.water")
    expected = 1000 * 9.81 * (1.0 - 0.02)
    pressure_error = abs(p[-1] - expected) / expected
    late_speed = max(s for s, ti in zip(speed, t) if ti >= 1.0)
    volume_change = max(abs(v - volume[0]) / volume[0] for v in volume)
    print(f"pressure at y = 0.02 m: {p[-1]:.1f} Pa (rho g h = {expected:.1f}), error {100 * pressure_error:.3f}% (bound 1%)")
    print(f"max node speed after 1 s: {1000 * late_speed:.3f} mm/s (bound 5 mm/s)")
    print(f"max volume change: {100 * volume_change:.4f}% (bound 0.1%)")
    return 0 if pressure_error <= 0.01 and late_speed <= 5e-3 and volume_change <= 1e-3 else 1


if __name__ == "__main__":
    sys.exit(main())
