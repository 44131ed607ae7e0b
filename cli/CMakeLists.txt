# The slidewave executable. Every cli/*.cpp but main.cpp goes into slidewave_cli, so that the
# subcommands and the progress reporter can be unit-tested, and so that stage owners add
# files (e.g. an `info` summary of their format) without editing this file.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(slidewave_cli STATIC ${cli_sources})
target_include_directories(slidewave_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(slidewave_cli PRIVATE SLIDEWAVE_VERSION="${PROJECT_VERSION}")
target_link_libraries(slidewave_cli
  PUBLIC slidewave_formats slidewave_solver slidewave_preproc slidewave_postproc
         CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE slidewave_warnings)

add_executable(slidewave main.cpp)
target_link_libraries(slidewave PRIVATE slidewave_cli slidewave_warnings)
