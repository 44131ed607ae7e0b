#!/usr/bin/python3
"""Sliding block: measures from RES/basal20 and RES/basal40, writes out/validation.json.

    validate.py RES_DIR OUT_JSON

- basal 20 deg: the acceleration of the block's mean velocity along the slope (momentum of
  its nodes over their lumped mass, from the snapshots), a least-squares line through
  u(t) = a t over the first second (or the run, if shorter), against
  g (sin 35 - cos 35 tan 20) = 2.702 m/s2, within 10% (issue 4). The mean velocity is what the
  closed form predicts for any shape of the block: the basal friction force is tan(phi_b)
  times the weight's normal component whatever the block does above its basal layer.
- basal 40 deg: the basal slip, the mean velocity along the slope of the nodes of the lowest
  row (n < 1.5 h) in the middle of the block (initially 0.125 m or more from its ends), its
  largest value over the run below 1% of the 20 deg block's mean speed at the same time
  (it stays put). The ends of a cohesionless block are faces steeper than phi and do
  collapse, on any base: the mean speed of the whole 40 deg block is reported too, and must
  stay below 20% of the 20 deg block's (its ends slump, its body does not slide).
- the gravel's volume of each run within 2%.
RES=ci: h = 2 cm (5 elements through the block) and 0.6 s: tolerances 15% on the
acceleration and 5% on the 40 deg block (the coarse mesh's basal layer is twice as thick,
its yield stress is the element's mean pressure, a cruder image of the basal contact).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import lab_tools as lt  # noqa: E402

vt = lt.vt
THETA = np.radians(35.0)
ALONG = np.array([np.cos(THETA), -np.sin(THETA)])   # down the slope
A_REF = lt.G * (np.sin(THETA) - np.cos(THETA) * np.tan(np.radians(20.0)))
VOLUME = 0.5 * 0.1   # m2: block 0.5 m x 0.1 m


NORMAL = np.array([np.sin(THETA), np.cos(THETA)])
ELEMENT = {"ci": 0.02, "full": 0.01}


def slope_speeds(run_folder):
    snaps = [s for s in lt.snapshots(run_folder) if s.node_mean_velocity("gravel") is not None]
    t = np.array([s.time for s in snaps])
    u = np.array([s.node_mean_velocity("gravel") @ ALONG for s in snaps])
    return t, u


def basal_slip(run_folder, h):
    """Mean along-slope velocity of the lowest row of nodes in the middle of the block."""
    t, u = [], []
    for s in lt.snapshots(run_folder):
        s_along, n = s.x @ ALONG, s.x @ NORMAL
        middle = (s_along > 0.325) & (s_along < 0.575) & (n < 1.5 * h)
        v = s.node_mean_velocity("gravel", middle)
        if v is not None:
            t.append(s.time)
            u.append(v @ ALONG)
    return np.array(t), np.array(u)


def main():
    res_dir, out = sys.argv[1], sys.argv[2]
    res = lt.resolution_of(res_dir)
    ci = res == "ci"
    acc_tol, stay_tol = (0.15, 0.05) if ci else (0.10, 0.01)
    b20, b40 = os.path.join(res_dir, "basal20"), os.path.join(res_dir, "basal40")
    t20, u20 = slope_speeds(b20)
    t40, u40 = slope_speeds(b40)
    fit = t20 <= 1.0 + 1e-9
    a = float(np.sum(t20[fit] * u20[fit]) / np.sum(t20[fit] ** 2))
    early = t20 <= 0.3 + 1e-9
    a_early = float(np.sum(t20[early] * u20[early]) / np.sum(t20[early] ** 2))
    q = [vt.near("basal 20 deg: acceleration of the mean velocity along the slope", a, A_REF, acc_tol * A_REF,
                 "m s-2", f"g (sin 35 - cos 35 tan 20) = {A_REF:.3f}",
                 f"least squares u = a t over t <= {t20[fit].max():.2f} s ({fit.sum()} snapshots; over the first "
                 f"0.3 s: {a_early:.3f}); tolerance {100 * acc_tol:.0f}%")]
    end = min(t40.max(), t20.max())
    u20_end = float(np.interp(end, t20, u20))
    ts, us = basal_slip(b40, ELEMENT.get(res, 0.01))
    slip = float(np.max(np.abs(us[ts <= end + 1e-9]))) / u20_end
    q.append(vt.at_most("basal 40 deg: largest basal slip in the middle / the 20 deg block's mean speed", slip, stay_tol,
                        "1", "stays put (issue 4: below 1%)",
                        f"over t <= {end:.2f} s; 20 deg block at {u20_end:.3f} m/s"))
    ratio = float(np.max(np.abs(u40[t40 <= end + 1e-9]))) / u20_end
    q.append(vt.at_most("basal 40 deg: largest mean speed of the whole block / the 20 deg block's", ratio, 0.2, "1",
                        "its ends slump (faces steeper than phi), its body stays", f"over t <= {end:.2f} s"))
    rows = []
    for name, folder in (("basal20", b20), ("basal40", b40)):
        mon = lt.monitors(folder)
        for item in lt.volume_quantities(mon, ["gravel"], {"gravel": VOLUME}):
            item["quantity"] = f"{name}: {item['quantity']}"
            q.append(item)
        rows += [(name, ti, ui) for ti, ui in zip(*slope_speeds(folder))]
    lt.write_csv(os.path.join(os.path.dirname(out), "sliding_block_speed.csv"), ["run", "time_s", "mean_speed_along_slope_m_s"], rows)
    lt.vt.write_validation(out, "sliding-block", res, q, reference="closed form g (sin theta - cos theta tan phi_b)",
                           resources=lt.load_resources([b20, b40]), end_time_s=float(t20.max()))


if __name__ == "__main__":
    main()
