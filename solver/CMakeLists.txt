# The PFEM engine (templated on dimension). Links no GDAL: typed structs in, HDF5 out.
slidewave_library(slidewave_solver
  PUBLIC slidewave_formats Eigen3::Eigen CGAL::CGAL TBB::tbb OpenMP::OpenMP_CXX slidewave_suitesparse
         hdf5::hdf5 fmt::fmt spdlog::spdlog)
