# One folder per area (formats, solver, preproc, postproc, cli), each with its CMakeLists.txt.
slidewave_add_subdirectories()
