# Results -> GeoTIFF, GeoJSON, NetCDF-CF, PNG.
slidewave_library(slidewave_postproc
  PUBLIC slidewave_formats GDAL::GDAL netCDF::netcdf hdf5::hdf5 fmt::fmt spdlog::spdlog)
