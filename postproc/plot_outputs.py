"""Plots of slidewave post: hydrographs, gauge and probe series, maps on a hillshade.

slidewave post runs this with the outputs it has just written:
    python3 plot_outputs.py OUT_DIR [--dem DEM.tif]
It reads OUT_DIR/sections.csv, OUT_DIR/probes.csv, OUT_DIR/maps/*.tif and
OUT_DIR/runup_line.geojson (each when present) and writes OUT_DIR/plots/*.png, each
through a temporary name renamed when complete. Needs numpy, matplotlib (Agg) and, for
the maps, GDAL's Python bindings (Debian: python3-numpy python3-matplotlib python3-gdal).
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# No timestamps or versions in the PNG metadata: identical outputs give identical plots.
PNG_METADATA = {"Software": None}


def save(fig, path):
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp.png")
    fig.savefig(tmp, dpi=120, metadata=PNG_METADATA)
    plt.close(fig)
    os.replace(tmp, path)


def read_csv(path):
    """Columns of a series CSV: {header: np.array}, NaN for empty cells."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for k, name in enumerate(header):
        columns[name] = np.array([float(r[k]) if k < len(r) and r[k] != "" else math.nan for r in body])
    return columns


def grouped(columns):
    """{station: {quantity: (units, values)}} from 'NAME.quantity [units]' headers."""
    out = {}
    for header, values in columns.items():
        if header == "time_s":
            continue
        label, _, units = header.partition(" [")
        station, _, quantity = label.rpartition(".")
        out.setdefault(station, {})[quantity] = (units.rstrip("]"), values)
    return out


def series_figure(time, stations, panels, title, path):
    """One panel per quantity in `panels` (quantity, axis label), one line per station."""
    present = [(q, label) for q, label in panels if any(q in s for s in stations.values())]
    if not present:
        return
    fig, axes = plt.subplots(len(present), 1, figsize=(8, 2.6 * len(present)), sharex=True, squeeze=False)
    for ax, (quantity, label) in zip(axes[:, 0], present):
        for name, quantities in sorted(stations.items()):
            if quantity in quantities:
                units, values = quantities[quantity]
                ax.plot(time, values, label=name)
                ax.set_ylabel(f"{label} [{units}]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", loc="best")
    axes[-1, 0].set_xlabel("time since release [s]")
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, path)


def hillshade(z, cell, azimuth=315.0, altitude=45.0):
    """Lambertian shading of a north-up DEM: the cosine between the surface normal and the
    direction of a sun at `azimuth` (degrees clockwise from north) and `altitude`."""
    dz_drow, dz_dcol = np.gradient(np.nan_to_num(z, nan=np.nanmean(z)), cell)
    dz_deast, dz_dnorth = dz_dcol, -dz_drow  # rows run southwards
    az, alt = math.radians(azimuth), math.radians(altitude)
    sun = (math.sin(az) * math.cos(alt), math.cos(az) * math.cos(alt), math.sin(alt))
    shade = (-dz_deast * sun[0] - dz_dnorth * sun[1] + sun[2]) / np.sqrt(dz_deast**2 + dz_dnorth**2 + 1.0)
    return np.clip(shade, 0, 1)


def runup_lines(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        data = json.load(f)
    lines = []
    for feature in data.get("features", []):
        geometry = feature.get("geometry") or {}
        if feature.get("properties", {}).get("kind") == "runup_line" and geometry.get("type") == "LineString":
            lines.append(np.array(geometry["coordinates"]))
    return lines


MAP_STYLE = {
    "eta_max": ("viridis", "max water-surface elevation"),
    "h_max": ("Blues", "max water depth"),
    "speed_max": ("magma", "max water speed"),
    "arrival_time": ("plasma_r", "arrival time"),
    "slide_h_max": ("copper_r", "max slide thickness"),
    "deposit_thickness": ("copper_r", "deposit thickness"),
    "bed_change": ("RdBu", "bed change"),
}


def plot_maps(out, dem_path):
    try:
        from osgeo import gdal
    except ImportError:
        sys.exit("plot_outputs.py: the maps need GDAL's Python bindings (Debian: python3-gdal)")
    gdal.UseExceptions()
    lines = runup_lines(os.path.join(out, "runup_line.geojson"))
    for name, (cmap, title) in MAP_STYLE.items():
        path = os.path.join(out, "maps", name + ".tif")
        if not os.path.exists(path):
            continue
        ds = gdal.Open(path)
        gt = ds.GetGeoTransform()
        band = ds.GetRasterBand(1)
        values = band.ReadAsArray().astype(float)
        values[values == band.GetNoDataValue()] = np.nan
        extent = (gt[0], gt[0] + gt[1] * ds.RasterXSize, gt[3] + gt[5] * ds.RasterYSize, gt[3])
        fig, ax = plt.subplots(figsize=(8, 8 * ds.RasterYSize / max(ds.RasterXSize, 1) + 0.8))
        if dem_path and os.path.exists(dem_path):
            # The DEM on the map's grid: the hillshade lines up with the cells.
            dem = gdal.Warp("", dem_path, format="MEM", outputBounds=(extent[0], extent[2], extent[1], extent[3]),
                            xRes=gt[1], yRes=-gt[5], resampleAlg="bilinear")
            z = dem.GetRasterBand(1).ReadAsArray().astype(float)
            ax.imshow(hillshade(z, gt[1]), cmap="gray", vmin=0, vmax=1, extent=extent, interpolation="bilinear")
        if name == "bed_change":
            limit = np.nanmax(np.abs(values)) if np.isfinite(values).any() else 1.0
            image = ax.imshow(values, cmap=cmap, extent=extent, alpha=0.8, vmin=-limit, vmax=limit)
        else:
            image = ax.imshow(values, cmap=cmap, extent=extent, alpha=0.8)
        for line in lines:
            ax.plot(line[:, 0], line[:, 1], color="red", linewidth=0.8)
        fig.colorbar(image, ax=ax, shrink=0.8, label=f"{title} [{band.GetUnitType()}]")
        ax.set_xlim(extent[0], extent[1])
        ax.set_ylim(extent[2], extent[3])
        ax.set_title(title + (" (red: runup line)" if lines else ""))
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        fig.tight_layout()
        save(fig, os.path.join(out, "plots", "map_" + name + ".png"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("--dem")
    args = parser.parse_args()
    os.makedirs(os.path.join(args.out, "plots"), exist_ok=True)
    sections = os.path.join(args.out, "sections.csv")
    if os.path.exists(sections):
        columns = read_csv(sections)
        series_figure(columns["time_s"], grouped(columns),
                      [("water_discharge", "water discharge"), ("slide_discharge", "slide discharge"),
                       ("water_max_level", "max water level")],
                      "Hydrographs at the sections", os.path.join(args.out, "plots", "hydrographs.png"))
    probes = os.path.join(args.out, "probes.csv")
    if os.path.exists(probes):
        columns = read_csv(probes)
        stations = grouped(columns)
        gauges = {k: v for k, v in stations.items() if "eta" in v}
        points = {k: v for k, v in stations.items() if "pressure" in v}
        series_figure(columns["time_s"], gauges, [("eta", "water-surface elevation"), ("depth", "depth")],
                      "Surface gauges", os.path.join(args.out, "plots", "gauges.png"))
        series_figure(columns["time_s"], points, [("pressure", "pressure"), ("vx", "vx"), ("vy", "vy"), ("vz", "vz")],
                      "Point probes", os.path.join(args.out, "plots", "probes.png"))
    if os.path.isdir(os.path.join(args.out, "maps")):
        plot_maps(args.out, args.dem)


if __name__ == "__main__":
    main()
