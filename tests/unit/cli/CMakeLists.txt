# The slidewave executable, end to end: exit codes and messages of `slidewave validate` on
# malformed case files (bad_cases/), good cases, usage errors, --version and --help.
set(driver ${CMAKE_CURRENT_SOURCE_DIR}/expect_command.cmake)
set(here ${CMAKE_CURRENT_SOURCE_DIR})

# slidewave_cli_test(NAME RC WORKDIR ARGS... [EXPECT texts...] [EXPECT_FROM file PREFIX p] [REJECT texts...])
function(slidewave_cli_test name rc workdir)
  cmake_parse_arguments(ARG "" "EXPECT_FROM;PREFIX" "ARGS;EXPECT;REJECT" ${ARGN})
  # Lists travel to the driver joined with "|": add_test would split them at ";".
  set(command $<TARGET_FILE:slidewave> ${ARG_ARGS})
  list(JOIN command "|" command)
  list(JOIN ARG_EXPECT "|" expect)
  list(JOIN ARG_REJECT "|" reject)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${command}" -DWORKDIR=${workdir}
                   -DEXPECT_RC=${rc} "-DEXPECT=${expect}" -DEXPECT_FROM=${ARG_EXPECT_FROM}
                   -DEXPECT_PREFIX=${ARG_PREFIX} "-DREJECT=${reject}" -P ${driver})
endfunction()

# Every bad case: exit code 3, each "# expect:" text of the file (or of its .expect sidecar
# when the file cannot hold comments) with its line, and never toml11's raw error art.
file(GLOB bad_cases CONFIGURE_DEPENDS ${here}/bad_cases/*.toml)
foreach(case_file ${bad_cases})
  get_filename_component(stem ${case_file} NAME_WE)
  set(expect_from ${case_file})
  if(EXISTS ${here}/bad_cases/${stem}.expect)
    set(expect_from ${here}/bad_cases/${stem}.expect)
  endif()
  slidewave_cli_test(cli.bad_case.${stem} 3 ${here}
    ARGS validate bad_cases/${stem}.toml
    EXPECT_FROM ${expect_from} PREFIX bad_cases/${stem}.toml
    EXPECT "problem"
    REJECT " --> " "[error]" "toml::")
endforeach()

# The same checks stop the stages before any work.
slidewave_cli_test(cli.prep_refuses_bad_case 3 ${here}
  ARGS prep bad_cases/negative_density.toml
  EXPECT "bad_cases/negative_density.toml:")

slidewave_cli_test(cli.missing_case_file 3 ${here}
  ARGS validate no_such_case.toml EXPECT "no_such_case.toml: no such file")
slidewave_cli_test(cli.good_case_in_subfolder 0 ${here}
  ARGS validate good_cases/nested/deeper/case.toml EXPECT "good_cases/nested/deeper/case.toml: valid")
slidewave_cli_test(cli.info_case_file 0 ${here}
  ARGS info good_cases/nested/deeper/case.toml EXPECT "name: nested lab case" "water: water")
slidewave_cli_test(cli.info_json 0 ${here}
  ARGS info --json fixtures/dam.geojson EXPECT "\"format\"")
slidewave_cli_test(cli.info_unknown_format 3 ${here}
  ARGS info fixtures/flume.geo EXPECT "format not recognised")

slidewave_cli_test(cli.usage_no_subcommand 2 ${here} EXPECT "A subcommand is required")
slidewave_cli_test(cli.usage_unknown_option 2 ${here}
  ARGS validate --frobnicate good_cases/nested/deeper/case.toml EXPECT "--frobnicate")
slidewave_cli_test(cli.usage_bad_progress 2 ${here}
  ARGS run --progress=sometimes x.toml EXPECT "sometimes")
slidewave_cli_test(cli.usage_negative_end_time 2 ${here} ARGS run --end-time=-1 x.toml)
slidewave_cli_test(cli.version 0 ${here} ARGS --version EXPECT "slidewave ${PROJECT_VERSION}")

# --help explains every option, of the program and of each subcommand.
set(common_options -v,--verbose -q,--quiet --log-level --progress --overwrite)
slidewave_cli_test(cli.help 0 ${here} ARGS --help
  EXPECT ${common_options} --version validate prep run post info "Exit codes" "130 / 143")
foreach(sub validate prep post)
  slidewave_cli_test(cli.help_${sub} 0 ${here} ARGS ${sub} --help EXPECT ${common_options} "CASE.toml")
endforeach()
slidewave_cli_test(cli.help_run 0 ${here} ARGS run --help
  EXPECT ${common_options} --restart --end-time --threads checkpoint_interval "130 stopped by Ctrl-C" "143 stopped by SIGTERM")
slidewave_cli_test(cli.help_info 0 ${here} ARGS info --help EXPECT ${common_options} --json FILE)

include(GoogleTest)
# The progress reporter (no terminal needed: the clock and the stream are injected).
add_executable(cli_progress_test progress_test.cpp)
target_link_libraries(cli_progress_test PRIVATE slidewave_cli GTest::gtest_main slidewave_warnings)
gtest_discover_tests(cli_progress_test TEST_PREFIX cli.)

# The demo case stays valid; common options work before and after the subcommand.
slidewave_cli_test(cli.demo_case_is_valid 0 ${PROJECT_SOURCE_DIR}/cases/demo
  ARGS validate case.toml EXPECT "case.toml: valid")
slidewave_cli_test(cli.common_options_before_subcommand 0 ${here}
  ARGS -vv --progress=never validate good_cases/nested/deeper/case.toml EXPECT "valid")
slidewave_cli_test(cli.common_options_after_subcommand 0 ${here}
  ARGS validate --log-level=debug --overwrite good_cases/nested/deeper/case.toml EXPECT "valid")
# Quiet by default like the GDAL utilities: -v adds information, -vv debugging.
slidewave_cli_test(cli.default_log_is_warnings_only 0 ${here}
  ARGS validate good_cases/nested/deeper/case.toml EXPECT "valid" REJECT "info:" "debug:")
slidewave_cli_test(cli.verbose_adds_information 0 ${here}
  ARGS -v validate good_cases/nested/deeper/case.toml EXPECT "info: good_cases" REJECT "debug:")
slidewave_cli_test(cli.very_verbose_adds_debugging 0 ${here}
  ARGS validate -vv good_cases/nested/deeper/case.toml EXPECT "info: good_cases" "debug: case folder")

# run_command_line twice in one process (no global logger left behind).
add_executable(cli_command_line_twice_test command_line_twice_test.cpp)
target_compile_definitions(cli_command_line_twice_test PRIVATE SLIDEWAVE_CLI_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(cli_command_line_twice_test PRIVATE slidewave_cli GTest::gtest_main slidewave_warnings)
gtest_discover_tests(cli_command_line_twice_test TEST_PREFIX cli.)
