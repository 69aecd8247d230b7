# Installs the build tree into a scratch prefix, then configures, builds and runs the consumer
# and the gPC MPC example against it. Invoked by ctest with -DBUILD_DIR=... -DSOURCE_DIR=...
# -DWORK_DIR=... -DDOCS=<docs/library.md>, whose gPC MPC example must be the example's code.
# The example's code (after its leading comment) must be a code block of the docs, verbatim.
file(READ ${SOURCE_DIR}/gpc_mpc_example.cpp example)
string(REGEX REPLACE "^(//[^\n]*\n)+" "" example "${example}")
file(READ ${DOCS} docs)
string(FIND "${docs}" "```cpp\n${example}```" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${DOCS} does not show tests/consumer/gpc_mpc_example.cpp verbatim")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "building the consumer failed: ${rc}")
endif()
# The installed package must not force the build machine's instruction set on its consumers.
file(READ ${WORK_DIR}/build/CMakeFiles/consumer.dir/flags.make consumer_flags)
if(consumer_flags MATCHES "-march")
  message(FATAL_ERROR "the installed package adds -march to its consumers: ${consumer_flags}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc)
  message(FATAL_ERROR "consumer returned ${rc}: ${out}")
endif()
message(STATUS "consumer printed ${out}")
execute_process(COMMAND ${WORK_DIR}/build/gpc_mpc_example RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc)
  message(FATAL_ERROR "the gPC MPC example returned ${rc}: ${out}")
endif()
message(STATUS "the gPC MPC example printed ${out}")
