# libFuzzer targets (clang only; GPCDDP_BUILD_FUZZERS): the scenario reader and the experiment
# command line. Every input that ever crashed lives in regressions/ and is replayed by ctest.
foreach(target fuzz_scenario fuzz_command_line)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE gpcddp::experiment gpcddp_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
add_test(NAME fuzz_scenario_regressions
         COMMAND fuzz_scenario -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/scenario
                 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scenario)
add_test(NAME fuzz_command_line_regressions
         COMMAND fuzz_command_line -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/command_line
                 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/command_line)
