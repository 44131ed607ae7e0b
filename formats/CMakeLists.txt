# Case file, georeference and results-file layout: shared by all stages, no numerics.
slidewave_library(slidewave_formats PUBLIC toml11::toml11 nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog)
