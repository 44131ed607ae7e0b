#!/usr/bin/python3
"""dambreak-koshizuka-2d: the issue-3 dam-break acceptance against Koshizuka & Oka (1996).

    validate.py RES_DIR OUT_JSON

From RES_DIR/run/monitors.h5: the surge front (extent.x_max) against the digitized front
(data/experiments/koshizuka_oka_1996_front_pysph.csv) for T in [0.8, 3] (within 10%), the
water volume against the initial column L x 2L (within 2%) until T = 3 and over the whole
run; plots in out/validation/.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import lab_validation as lv  # noqa: E402

L = 0.146  # m, the column width of dambreak.geo


def main():
    res_dir, out_json = sys.argv[1], sys.argv[2]
    quantities, plots, monitors = lv.dambreak_quantities(res_dir, L, L * 2 * L, lv.KOSHIZUKA_OKA)
    lv.write_case_validation(out_json, "dambreak-koshizuka-2d", res_dir, quantities, plots, monitors,
                             "Koshizuka & Oka (1996), digitized by pysph", mesh_size_m=lv.mesh_size(res_dir, L / 20))
    return 0


if __name__ == "__main__":
    sys.exit(main())
