#!/usr/bin/python3
"""Bingham layer on a 30 deg incline: measures RES/flowing and RES/thin, writes out/validation.json.

    validate.py RES_DIR OUT_JSON

Frame: s along the bed (down the slope), n its normal (height above the bed).
- thin (0.8 h_c): the largest speed of the mud nodes in the middle of the layer (initially
  more than 5 H from both free ends) over the run, over the Newtonian speed scale
  rho g sin(theta) H^2 / (2 mu): below 1% (issue 4).
- flowing (1.5 h_c): the nodes within 0.15 m (along s) of the layer's centroid, at the
  snapshot where their plug is fastest. The film solution is the steady state of an infinite
  layer: the middle of the finite layer approaches it (97% at 0.7 s), then slows as the
  layer stretches (its upstream end, tapering below h_c, stays where it is while the front
  runs on: 15% below the film solution at 2 s). Their along-slope speed in 8 bins of n
  against the film solution
  (data/experiments/analytic_benchmarks.md) for the local thickness H' (the highest node
  there): yield surface y0 = H' - h_c, u = (rho g sin(theta)/mu)(y0 n - n^2/2) below it,
  u_plug = rho g sin(theta) y0^2 / (2 mu) above. Checked within 10%: the plug speed (mean
  above y0), the largest deviation of the profile over u_plug, and y0 fitted to the profile
  (one-parameter least squares of the same formula).
- the mud's volume in each run within 2%.
RES=ci: 5 elements through the layer (h = H/5) and 1 s: profile and plug within 20%
(the film solution is quadratic over 3 elements below the yield surface there), thin
layer below 2% (its free ends creep and the middle window is narrower in elements).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import lab_tools as lt  # noqa: E402

vt = lt.vt
THETA = np.radians(30.0)
ALONG = np.array([np.cos(THETA), -np.sin(THETA)])
NORMAL = np.array([np.sin(THETA), np.cos(THETA)])
RHO, MU, TAU0 = 1800.0, 50.0, 1000.0
DRIVE = RHO * lt.G * np.sin(THETA)          # rho g sin(theta), Pa/m
HC = TAU0 / DRIVE
H_THIN, H_FLOW = 0.09062, 0.16991
LENGTH = 2.0


def film(n, y0):
    n = np.asarray(n)
    return np.where(n < y0, DRIVE / MU * (y0 * n - 0.5 * n * n), DRIVE * y0 * y0 / (2 * MU))


def thin_quantities(folder, tol):
    scale = DRIVE * H_THIN ** 2 / (2 * MU)
    worst = 0.0
    for snap in lt.snapshots(folder):
        sel = snap.material_nodes("mud")
        s = snap.x[sel] @ ALONG
        middle = (s > 0.5 + 5 * H_THIN) & (s < 0.5 + LENGTH - 5 * H_THIN)
        if middle.any():
            worst = max(worst, float(np.max(np.linalg.norm(snap.v[sel][middle], axis=1))))
    return [vt.at_most("thin layer (0.8 h_c): largest speed in the middle / Newtonian scale", worst / scale, tol, "1",
                       f"stays (below 1%); scale rho g sin(theta) H^2 / (2 mu) = {scale:.3f} m/s",
                       f"largest speed {worst:.2e} m/s")]


def middle_window(snap):
    """Heights, speeds along the slope and centre of the nodes within 0.15 m of the centroid."""
    sel = snap.material_nodes("mud")
    x, v = snap.x[sel], snap.v[sel]
    s, n, u = x @ ALONG, x @ NORMAL, v @ ALONG
    s_mid = snap.centroid("mud") @ ALONG
    window = np.abs(s - s_mid) < 0.15
    return n[window], u[window], s_mid


def plug_speed(snap):
    n_w, u_w, _ = middle_window(snap)
    above = n_w > n_w.max() - HC
    return float(u_w[above].mean()) if above.any() else -1.0


def flowing_quantities(folder, tol, plot_path):
    snaps = [s for s in lt.snapshots(folder) if s.centroid("mud") is not None]
    snap = max(snaps, key=plug_speed)
    n_w, u_w, s_mid = middle_window(snap)
    window = n_w
    height = float(n_w.max())
    y0 = height - HC
    u_plug = DRIVE * y0 ** 2 / (2 * MU)
    edges = np.linspace(0.0, height, 9)
    centres, means = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        b = (n_w >= lo) & (n_w <= hi)
        if b.any():
            centres.append(float(n_w[b].mean()))
            means.append(float(u_w[b].mean()))
    centres, means = np.array(centres), np.array(means)
    deviation = float(np.max(np.abs(means - film(centres, y0)))) / u_plug
    plug = float(u_w[n_w > y0].mean()) if (n_w > y0).any() else None
    candidates = np.linspace(0.2 * y0, min(2.0 * y0, height), 400)
    errors = [np.sum((film(n_w, c) - u_w) ** 2) for c in candidates]
    y0_fit = float(candidates[int(np.argmin(errors))])
    note = (f"t = {snap.time:.2f} s (fastest plug; at the end t = {snaps[-1].time:.2f} s: {plug_speed(snaps[-1]):.4f} m/s), "
            f"window s = {s_mid:.2f} +- 0.15 m, local thickness H' = {height:.4f} m (initial {H_FLOW}), {len(window)} nodes")
    q = [vt.near("flowing layer (1.5 h_c): plug speed (mean above the yield surface)", plug, u_plug, tol * u_plug,
                 "m s-1", f"film solution rho g sin(theta) y0^2 / (2 mu) = {u_plug:.4f}", note),
         vt.at_most("flowing layer: largest deviation of the profile from the film solution / u_plug", deviation,
                    tol, "1", "film solution (analytic_benchmarks.md)", "8 bins through the thickness"),
         vt.near("flowing layer: yield surface height fitted to the profile", y0_fit, y0, tol * y0, "m",
                 f"H' - h_c = {y0:.4f}", "least squares of the film formula over y0")]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.plot(u_w, n_w, ".", ms=3, alpha=0.4, label="nodes in the window")
        ax.plot(means, centres, "o", label="bin means")
        nn = np.linspace(0, height, 100)
        ax.plot(film(nn, y0), nn, "k-", label="film solution")
        ax.axhline(y0, color="grey", ls=":", label="yield surface y0")
        ax.set_xlabel("speed along the slope (m/s)")
        ax.set_ylabel("height above the bed n (m)")
        ax.set_title(f"Bingham layer on 30 deg, t = {snap.time:.2f} s")
        ax.legend(fontsize=7)
        fig.tight_layout()
        os.makedirs(os.path.dirname(plot_path), exist_ok=True)
        fig.savefig(plot_path, dpi=100)
    except ImportError:
        pass
    lt.write_csv(os.path.join(os.path.dirname(plot_path), "..", "incline_profile.csv"), ["n_m", "u_m_s", "film_u_m_s"],
                 [(c, m, float(film(c, y0))) for c, m in zip(centres, means)])
    return q


def main():
    res_dir, out = sys.argv[1], sys.argv[2]
    res = lt.resolution_of(res_dir)
    tol_flow, tol_thin = (0.20, 0.02) if res == "ci" else (0.10, 0.01)
    flowing, thin = os.path.join(res_dir, "flowing"), os.path.join(res_dir, "thin")
    out_dir = os.path.dirname(os.path.abspath(out))
    plot = os.path.join(out_dir, "plots", "incline_profile.png")
    q = flowing_quantities(flowing, tol_flow, plot) + thin_quantities(thin, tol_thin)
    area = {"flowing": H_FLOW * LENGTH, "thin": H_THIN * LENGTH}
    for name, folder in (("flowing", flowing), ("thin", thin)):
        for item in lt.volume_quantities(lt.monitors(folder), ["mud"], {"mud": area[name]}):
            item["quantity"] = f"{name}: {item['quantity']}"
            q.append(item)
    plots = [os.path.relpath(plot, os.path.dirname(os.path.abspath(__file__)))] if os.path.exists(plot) else []
    vt.write_validation(out, "bingham-incline", res, q, reference="film solution, data/experiments/analytic_benchmarks.md",
                        resources=lt.load_resources([flowing, thin]), plots=plots)


if __name__ == "__main__":
    main()
