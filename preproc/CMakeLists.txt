# Rasters, vectors and .geo files -> meshes with physical groups (GDAL, gmsh).
slidewave_library(slidewave_preproc
  PUBLIC slidewave_formats GDAL::GDAL slidewave_gmsh fmt::fmt spdlog::spdlog
  PRIVATE Eigen3::Eigen)
