#!/usr/bin/python3
"""A real-terrain test case on the SRTM DEM of Big Tujunga (California): a hypothetical
reservoir behind a dam footprint at the real Big Tujunga Dam site and a hypothetical rock
slide on the flank above it, so that prep is tried on rough, real terrain with a real CRS.

Inputs:  data/tujunga/srtm_bigtujunga30m_utm11.tif (copy of the shared SRTM cut, EPSG:32611)
Writes:  data/tujunga/failure_surface.tif   elevations of an ellipsoidal sliding surface
         data/tujunga/dam.geojson           dam footprint (rectangle across the canyon)
         data/tujunga/points.geojson        reservoir seed, slide centre
Every choice is printed and documented in data/tujunga/README.md.

Run with Debian's python3 (numpy, osgeo.gdal): /usr/bin/python3 scripts/make_tujunga_data.py
"""
import json
import math
import os
import sys

import numpy as np
from osgeo import gdal, ogr, osr

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from geodata_io import write_geojson, write_geotiff  # noqa: E402

gdal.UseExceptions()

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "tujunga")
DEM = os.path.join(HERE, "srtm_bigtujunga30m_utm11.tif")

DAM_LON, DAM_LAT = -118.1876, 34.2942  # Big Tujunga Dam (published coordinates)
CREST = 770.0            # hypothetical crest (m a.s.l.), 70-80 m above the SRTM valley floor
LEVEL = 760.0            # hypothetical reservoir level (m a.s.l.)
DAM_THICKNESS = 45.0     # plan thickness of the footprint (m)
SEARCH_RADIUS = 150.0    # the dam axis is the narrowest section within this distance of the site
UPSTREAM_POINT = (391600.0, 3796100.0)  # in the canyon upstream of the dam (UTM 11N)
SLIDE_CENTRE = (391150.0, 3796420.0)    # on the north-west flank above the reservoir (UTM 11N)
SLIDE_AXES = (380.0, 260.0, 110.0)      # ellipsoid semi-axes: downslope, across slope, vertical (m)
AOI = (390000.0, 3794700.0, 393000.0, 3797200.0)  # case AOI (UTM 11N): lake, dam and slide
WINDOW_MARGIN = 300.0    # the failure surface is written for the AOI plus this margin only
SLIDE_CENTRE_HEIGHT = 25.0              # ellipsoid centre above the mean-slope plane (m)


class Dem:
    def __init__(self, path):
        ds = gdal.Open(path)
        self.gt = ds.GetGeoTransform()
        self.srs = ds.GetSpatialRef()
        band = ds.GetRasterBand(1)
        self.z = band.ReadAsArray().astype(np.float64)
        self.nodata = band.GetNoDataValue()
        rows, cols = self.z.shape
        self.e = self.gt[0] + self.gt[1] * (np.arange(cols) + 0.5)
        self.n = self.gt[3] + self.gt[5] * (np.arange(rows) + 0.5)

    def at(self, e, n):
        c = int((e - self.gt[0]) / self.gt[1])
        r = int((n - self.gt[3]) / self.gt[5])
        return self.z[r, c]


def dam_site_utm(srs):
    wgs84 = osr.SpatialReference()
    wgs84.ImportFromEPSG(4326)
    wgs84.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    e, n, _ = osr.CoordinateTransformation(wgs84, srs).TransformPoint(DAM_LON, DAM_LAT)
    return e, n


def wet_span(dem, e, n, direction, level):
    """Length of the section through (e, n) along `direction` that lies below `level`."""
    ends = []
    for sign in (-1.0, 1.0):
        s = 0.0
        while s < 1500.0 and dem.at(e + sign * s * direction[0], n + sign * s * direction[1]) < level:
            s += 10.0
        ends.append(s)
    return ends


def dam_axis(dem, site):
    """Narrowest cross-section below the crest near the published site (angle step 5 deg)."""
    best = None
    for de in np.arange(-SEARCH_RADIUS, SEARCH_RADIUS + 1, 30.0):
        for dn in np.arange(-SEARCH_RADIUS, SEARCH_RADIUS + 1, 30.0):
            e, n = site[0] + de, site[1] + dn
            if dem.at(e, n) >= LEVEL - 40.0:
                continue  # the axis must cross the canyon floor
            for angle in range(0, 180, 5):
                a = math.radians(angle)
                direction = (math.cos(a), math.sin(a))
                ends = wet_span(dem, e, n, direction, CREST)
                if best is None or sum(ends) < best[0]:
                    best = (sum(ends), e, n, direction, ends)
    return best


def footprint(e, n, direction, ends):
    """Rectangle across the canyon, extended 60 m into the abutments above the crest."""
    u = direction
    v = (-u[1], u[0])
    a, b = ends[0] + 60.0, ends[1] + 60.0
    t = 0.5 * DAM_THICKNESS
    ring = ogr.Geometry(ogr.wkbLinearRing)
    for s, w in ((-a, -t), (b, -t), (b, t), (-a, t), (-a, -t)):
        ring.AddPoint_2D(e + s * u[0] + w * v[0], n + s * u[1] + w * v[1])
    polygon = ogr.Geometry(ogr.wkbPolygon)
    polygon.AddGeometry(ring)
    return polygon


def downslope_direction(dem, e, n, radius=150.0):
    """Unit vector of steepest descent of the DEM, from a least-squares plane within `radius`."""
    E, N = np.meshgrid(dem.e, dem.n)
    near = (E - e) ** 2 + (N - n) ** 2 < radius ** 2
    A = np.column_stack([E[near] - e, N[near] - n, np.ones(near.sum())])
    (gx, gy, _), *_ = np.linalg.lstsq(A, dem.z[near], rcond=None)
    g = math.hypot(gx, gy)
    return (-gx / g, -gy / g), math.degrees(math.atan(g))


def ellipsoid_failure_surface(dem, centre, axes, direction, slope_deg):
    """An ellipsoid sheared to follow the mean slope: below the plane through the DEM at
    `centre` with the mean slope, F = plane + SLIDE_CENTRE_HEIGHT - c sqrt(1 - (s/a)^2 - (t/b)^2)
    (s downslope, t across). Clipped to the DEM: F = min(DEM, F) inside the ellipse footprint,
    F = DEM elsewhere (no slide). Deepest point: c - SLIDE_CENTRE_HEIGHT below the plane."""
    E, N = np.meshgrid(dem.e, dem.n)
    de, dn = E - centre[0], N - centre[1]
    along = de * direction[0] + dn * direction[1]
    across = -de * direction[1] + dn * direction[0]
    q = 1.0 - (along / axes[0]) ** 2 - (across / axes[1]) ** 2
    plane = dem.at(*centre) - math.tan(math.radians(slope_deg)) * along
    bowl = plane + SLIDE_CENTRE_HEIGHT - axes[2] * np.sqrt(np.maximum(q, 0.0))
    return np.where(q > 0.0, np.minimum(dem.z, bowl), dem.z), dem.at(*centre) + SLIDE_CENTRE_HEIGHT


def lake_volume(dem, level, seed, dam_mask):
    """Volume below `level` connected to `seed` (4-neighbours), the dam cells being a barrier."""
    wet = (dem.z < level) & ~dam_mask
    r = int((seed[1] - dem.gt[3]) / dem.gt[5])
    c = int((seed[0] - dem.gt[0]) / dem.gt[1])
    lake = np.zeros_like(wet)
    lake[r, c] = True
    while True:
        grown = lake.copy()
        grown[1:, :] |= lake[:-1, :]
        grown[:-1, :] |= lake[1:, :]
        grown[:, 1:] |= lake[:, :-1]
        grown[:, :-1] |= lake[:, 1:]
        grown &= wet
        if (grown == lake).all():
            break
        lake = grown
    return float(((level - dem.z) * lake).sum() * abs(dem.gt[1] * dem.gt[5])), lake


def main():
    dem = Dem(DEM)
    site = dam_site_utm(dem.srs)
    _, e, n, direction, ends = dam_axis(dem, site)
    dam = footprint(e, n, direction, ends)
    write_geojson(os.path.join(HERE, "dam.geojson"), [("hypothetical dam at Big Tujunga Dam", dam)], dem.srs)

    slope_dir, slope_deg = downslope_direction(dem, *SLIDE_CENTRE)
    fs, zc = ellipsoid_failure_surface(dem, SLIDE_CENTRE, SLIDE_AXES, slope_dir, slope_deg)
    # Only a window around the AOI is written (a grid different from the DEM's: prep resamples it).
    c0 = int((AOI[0] - WINDOW_MARGIN - dem.gt[0]) / dem.gt[1])
    c1 = int((AOI[2] + WINDOW_MARGIN - dem.gt[0]) / dem.gt[1]) + 1
    r0 = int((AOI[3] + WINDOW_MARGIN - dem.gt[3]) / dem.gt[5])
    r1 = int((AOI[1] - WINDOW_MARGIN - dem.gt[3]) / dem.gt[5]) + 1
    window = fs[r0:r1, c0:c1]
    write_geotiff(os.path.join(HERE, "failure_surface.tif"), window,
                  (dem.gt[0] + c0 * dem.gt[1], dem.gt[1], 0.0, dem.gt[3] + r0 * dem.gt[5], 0.0, dem.gt[5]), dem.srs,
                  "hypothetical ellipsoidal sliding surface (see README.md)",
                  "scripts/make_tujunga_data.py from the SRTM DEM")

    # Seed: the lowest DEM cell within 300 m of the upstream point.
    E, N = np.meshgrid(dem.e, dem.n)
    near = (E - UPSTREAM_POINT[0]) ** 2 + (N - UPSTREAM_POINT[1]) ** 2 < 300.0 ** 2
    k = np.argmin(np.where(near, dem.z, np.inf))
    seed = (float(E.flat[k]), float(N.flat[k]))
    pts = []
    for name, (x, y) in (("reservoir seed", seed), ("slide centre", SLIDE_CENTRE)):
        p = ogr.Geometry(ogr.wkbPoint)
        p.AddPoint_2D(x, y)
        pts.append((name, p))
    write_geojson(os.path.join(HERE, "points.geojson"), pts, dem.srs)

    # Volumes on the DEM grid (cells whose centre lies in the footprint are the dam).
    dam_mask = np.zeros(dem.z.shape, dtype=bool)
    minx, maxx, miny, maxy = dam.GetEnvelope()
    rows = np.nonzero((dem.n >= miny) & (dem.n <= maxy))[0]
    cols = np.nonzero((dem.e >= minx) & (dem.e <= maxx))[0]
    for r in rows:
        for c in cols:
            p = ogr.Geometry(ogr.wkbPoint)
            p.AddPoint_2D(float(dem.e[c]), float(dem.n[r]))
            dam_mask[r, c] = dam.Contains(p)
    lake_m3, lake = lake_volume(dem, LEVEL, seed, dam_mask)
    thickness = dem.z - fs
    lr, lc = np.nonzero(lake)
    facts = {
        "aoi": list(AOI),
        "dam_site_published_utm11": [round(site[0], 1), round(site[1], 1)],
        "dam_axis_point": [round(e, 1), round(n, 1)],
        "dam_axis_direction": [round(direction[0], 4), round(direction[1], 4)],
        "dam_length_m": round(sum(ends) + 120.0, 1),
        "crest_m": CREST, "level_m": LEVEL, "seed": seed,
        "slide_downslope_direction": [round(slope_dir[0], 4), round(slope_dir[1], 4)],
        "slide_mean_slope_deg": round(slope_deg, 1),
        "slide_ellipsoid_centre": [SLIDE_CENTRE[0], SLIDE_CENTRE[1], round(zc, 1)],
        "slide_volume_m3": round(float(thickness.sum() * 900.0), -3),
        "slide_max_thickness_m": round(float(thickness.max()), 1),
        "lake_volume_m3": round(lake_m3, -3),
        "lake_extent_utm11": [float(dem.e[lc.min()]) - 15, float(dem.n[lr.max()]) - 15,
                              float(dem.e[lc.max()]) + 15, float(dem.n[lr.min()]) + 15],
    }
    json.dump(facts, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
