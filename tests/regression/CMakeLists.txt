# Small end-to-end cases, one folder each.
slidewave_add_subdirectories()
