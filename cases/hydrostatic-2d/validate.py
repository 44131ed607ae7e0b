#!/usr/bin/python3
"""hydrostatic-2d: the issue-3 acceptance of a column at rest (README.md).

    validate.py RES_DIR OUT_JSON

From RES_DIR/run/monitors.h5: the pressure of probe `bottom` (2 cm above the floor) at the
end against rho g (H - 0.02) within 1%, the largest node speed after 1 s below 5 mm/s, the
water volume within 0.1% of the first step's over the 2 s; plots in out/validation/.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import lab_validation as lv  # noqa: E402

H, PROBE_HEIGHT = 1.0, 0.02  # m: the column of column.geo, the probe of case.toml


def main():
    res_dir, out_json = sys.argv[1], sys.argv[2]
    expected = 1000 * lv.G * (H - PROBE_HEIGHT)
    quantities, plots, monitors = lv.hydrostatic_quantities(res_dir, "bottom", expected, "h = 0.98 m")
    lv.write_case_validation(out_json, "hydrostatic-2d", res_dir, quantities, plots, monitors,
                             "hydrostatics: p = rho g (H - y)", mesh_size_m=lv.mesh_size(res_dir, 0.025))
    return 0


if __name__ == "__main__":
    sys.exit(main())
