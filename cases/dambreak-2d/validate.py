#!/usr/bin/python3
"""dambreak-2d: the issue-3 acceptance on one run (README.md says what and why).

    validate.py RES_DIR OUT_JSON

From RES_DIR/run/monitors.h5: the surge front (extent.x_max) against both Martin & Moyce
series for T in [0.8, 3] (within 10%), the water volume against the initial column a x 2a
(within 2%) until T = 3 and over the whole run; plots in out/validation/.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import lab_validation as lv  # noqa: E402

A = 0.05715  # m, the column width of dambreak.geo


def main():
    res_dir, out_json = sys.argv[1], sys.argv[2]
    quantities, plots, monitors = lv.dambreak_quantities(res_dir, A, A * 2 * A, lv.MARTIN_MOYCE)
    lv.write_case_validation(out_json, "dambreak-2d", res_dir, quantities, plots, monitors,
                             "Martin & Moyce (1952), n^2 = 2", mesh_size_m=lv.mesh_size(res_dir, A / 20))
    return 0


if __name__ == "__main__":
    sys.exit(main())
