# formats: the case-file reader (values, defaults, every problem at once) and atomic writes.
include(GoogleTest)
add_executable(formats_test case_file_test.cpp case_doc_test.cpp atomic_file_test.cpp)
# The doc test reads docs/case-file.md from the source tree.
target_compile_definitions(formats_test PRIVATE SLIDEWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(formats_test PRIVATE slidewave_formats GTest::gtest_main slidewave_warnings)
gtest_discover_tests(formats_test TEST_PREFIX formats.)
