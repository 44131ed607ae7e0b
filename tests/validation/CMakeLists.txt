# Coarse validations against data/, one folder each.
slidewave_add_subdirectories()
