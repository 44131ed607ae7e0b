# Results -> GeoTIFF, GeoJSON, NetCDF-CF, PNG.
slidewave_library(slidewave_postproc
  PUBLIC slidewave_formats slidewave_solver GDAL::GDAL netCDF::netcdf hdf5::hdf5 fmt::fmt spdlog::spdlog)

# The plotting script travels inside the executable (a generated header holding its text),
# so `slidewave post` finds it wherever the binary is, without an install step.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/plot_outputs.py SLIDEWAVE_PLOT_SCRIPT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/plot_script.hpp
     CONTENT "// Generated from postproc/plot_outputs.py by postproc/CMakeLists.txt.\n#pragma once\nnamespace slidewave::postproc {\ninline constexpr const char* kPlotScript = R\"slidewave_plot(@SLIDEWAVE_PLOT_SCRIPT@)slidewave_plot\";\n}\n"
     @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plot_outputs.py)
target_include_directories(slidewave_postproc PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
