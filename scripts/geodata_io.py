"""Writers shared by the data scripts (scripts/make_*_data.py): one Float32 GeoTIFF band and
a GeoJSON layer of named features, each written to a temporary name and renamed when complete,
so that an interrupted script never leaves half a raster where prep would read it.

Needs Debian's python3 with numpy and osgeo (GDAL).
"""
import os

import numpy as np
from osgeo import gdal, ogr

gdal.UseExceptions()

NODATA = -9999.0
# Lossless and compact for smooth elevation fields: floating-point predictor, tiles.
GEOTIFF_OPTIONS = ["COMPRESS=DEFLATE", "PREDICTOR=3", "TILED=YES"]


def write_geotiff(path, array, geotransform, srs, description, source):
    """One Float32 band of elevations in metres (nodata -9999), its CRS, a band description
    and a SOURCE metadata item naming the script that made it."""
    tmp = path + ".partial.tif"
    ds = gdal.GetDriverByName("GTiff").Create(tmp, array.shape[1], array.shape[0], 1, gdal.GDT_Float32,
                                              GEOTIFF_OPTIONS)
    ds.SetGeoTransform(tuple(geotransform))
    ds.SetSpatialRef(srs)
    band = ds.GetRasterBand(1)
    band.WriteArray(np.asarray(array).astype(np.float32))
    band.SetNoDataValue(NODATA)
    band.SetDescription(description)
    band.SetUnitType("m")
    ds.SetMetadataItem("SOURCE", source)
    ds = None  # closes and flushes the file before the rename
    os.replace(tmp, path)


def write_geojson(path, features, srs):
    """A layer named after the file, one string field `name`; features = [(name, geometry)],
    all of the first geometry's type. Coordinates rounded to 0.01 (centimetres in a UTM CRS)."""
    tmp = path + ".partial.geojson"
    if os.path.exists(tmp):
        os.remove(tmp)
    ds = ogr.GetDriverByName("GeoJSON").CreateDataSource(tmp)
    layer = ds.CreateLayer(os.path.splitext(os.path.basename(path))[0], srs, features[0][1].GetGeometryType(),
                           ["COORDINATE_PRECISION=2", "RFC7946=NO"])
    layer.CreateField(ogr.FieldDefn("name", ogr.OFTString))
    for name, geometry in features:
        feature = ogr.Feature(layer.GetLayerDefn())
        feature.SetField("name", name)
        feature.SetGeometry(geometry)
        layer.CreateFeature(feature)
    ds = None
    os.replace(tmp, path)
