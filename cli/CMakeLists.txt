# The slidewave executable (built once cli/ has sources).
