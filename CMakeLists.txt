cmake_minimum_required(VERSION 3.25)
project(gpcddp VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Receding-horizon DDP under parametric uncertainty (generalized polynomial chaos)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GPCDDP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GPCDDP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(GPCDDP_BUILD_APPS "Build the applications" ON)
option(GPCDDP_BUILD_IPOPT_BASELINE
       "Build bench/ipopt_vs_gpc_cddp (needs coinor-libipopt-dev and the apps)" OFF)
# Everything is built from source on the machine that runs it (the set-up scripts do so), so
# using the build machine's instruction set is safe; it lets Eigen use AVX2 and FMA (about 3x on
# the DDP's matrix products). AVX-512 stays off: GCC 12 reports false -Wmaybe-uninitialized
# warnings in its AVX-512 intrinsics under Eigen, and it gains little at these matrix sizes.
# Turn the option off to build portable binaries.
# The tuning stays generic: GCC contracts a * b + c into fused multiply-adds in C++
# (-ffp-contract=fast is its default there, even with -std=c++20), and where it does depends on
# the tuning (among other things the Zen tunings avoid FMA chains; turning only that off still
# left the numbers different), so tuning for the CPU made the numbers depend on the build
# machine: an AMD build's quadrotor solve from hover ended at cost 3319 where Intel's ended at
# 1167. With generic tuning they depend only on the compiler and the instruction set (an AMD
# build is bitwise identical to a -march=x86-64-v3 one; no measurable speed difference).
option(GPCDDP_NATIVE
       "Compile for the build machine's instruction set (-march=native -mtune=generic, no AVX-512)" ON)
if(GPCDDP_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native" GPCDDP_HAS_MARCH_NATIVE)
  if(GPCDDP_HAS_MARCH_NATIVE)
    # For this project's own targets only: an installed gpcddp does not impose them on its
    # consumers (see gpcddp_add_module for how their Eigen layouts still agree).
    set(GPCDDP_ARCH_FLAGS -march=native -mtune=generic -mno-avx512f)
    add_compile_options(${GPCDDP_ARCH_FLAGS})
  endif()
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer for the whole build (tests included). -O1 keeps
# the instrumented suite fast enough for CI; clang builds it about twice as fast as GCC, and
# full -g makes GCC's sanitized compile several times slower, so only line tables are kept.
option(GPCDDP_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(GPCDDP_SANITIZE)
  add_compile_options(-O1 -fno-omit-frame-pointer -fsanitize=address,undefined
                      -fno-sanitize-recover=all)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-gline-tables-only)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets (tests/fuzz): clang only. The code under fuzzing (the apps' scenario and
# command-line layer) gets coverage instrumentation; use it with GPCDDP_SANITIZE in a separate
# build directory.
option(GPCDDP_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
if(GPCDDP_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GPCDDP_BUILD_FUZZERS needs clang (CXX=clang++)")
  endif()
  if(NOT GPCDDP_BUILD_APPS OR NOT GPCDDP_BUILD_TESTS)
    message(FATAL_ERROR "GPCDDP_BUILD_FUZZERS needs GPCDDP_BUILD_APPS and GPCDDP_BUILD_TESTS")
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Realizations distributed over MPI ranks (OpenMPI from Debian): on when MPI is found. The
# programs then also run under mpirun / srun; started alone they never touch MPI.
find_package(MPI COMPONENTS CXX QUIET)
option(GPCDDP_WITH_MPI "Distribute campaigns over MPI ranks (needs MPI)" ${MPI_CXX_FOUND})
if(GPCDDP_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "GPCDDP_WITH_MPI needs an MPI library (Debian: libopenmpi-dev openmpi-bin)")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Boost 1.74 REQUIRED)

# Precompiled headers: Eigen (and GoogleTest in the tests) are parsed once per target instead of
# once per translation unit (measured: the full GCC build's CPU time -8 %; -O3 code generation of
# the Eigen kernels, not parsing, is most of the rest).
option(GPCDDP_PCH "Precompile the heavy third-party headers of each target" ON)
function(gpcddp_precompile target)
  if(GPCDDP_PCH)
    target_precompile_headers(${target} PRIVATE <Eigen/Dense> <memory> <string> <vector> ${ARGN})
  endif()
endfunction()

# Common warning set for every target of the project (not exported).
add_library(gpcddp_warnings INTERFACE)
target_compile_options(gpcddp_warnings INTERFACE -Wall -Wextra -Wpedantic)

# Adds a module library gpcddp::<name> with include/ and src/ below <dir>.
function(gpcddp_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(gpcddp_${name} ${ARG_SOURCES})
  add_library(gpcddp::${name} ALIAS gpcddp_${name})
  set_target_properties(gpcddp_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME gpcddp_${name})
  target_include_directories(gpcddp_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(gpcddp_${name} PUBLIC ${ARG_PUBLIC_DEPS}
                        PRIVATE ${ARG_PRIVATE_DEPS} $<BUILD_INTERFACE:gpcddp_warnings>)
  target_compile_features(gpcddp_${name} PUBLIC cxx_std_20)
  # Eigen's object layout (the alignment of fixed-size members) follows the vector width the
  # compiler targets; pinning both alignments to AVX's 32 bytes makes the library's layouts and
  # a consumer's agree whatever the consumer's -march (an SSE build only over-aligns).
  target_compile_definitions(gpcddp_${name} PUBLIC EIGEN_MAX_ALIGN_BYTES=32
                                                   EIGEN_MAX_STATIC_ALIGN_BYTES=32)
  gpcddp_precompile(gpcddp_${name})
  install(TARGETS gpcddp_${name} EXPORT gpcddpTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(uq)
add_subdirectory(ddp)
add_subdirectory(montecarlo)
add_subdirectory(mpc)
add_subdirectory(gpc)

if(GPCDDP_BUILD_APPS)
  find_package(HDF5 REQUIRED COMPONENTS C CXX)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_subdirectory(apps)
endif()

# The Python package (python/): built when Debian's python3-dev and pybind11-dev are present.
# Debian's /usr/bin/python3 is the interpreter unless Python3_EXECUTABLE says otherwise (the
# python3 first on PATH may be another one, without NumPy).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
# A sanitized extension would need the sanitizer runtime preloaded into the interpreter.
if(Python3_FOUND AND pybind11_FOUND AND NOT GPCDDP_SANITIZE)
  set(GPCDDP_PYTHON_DEFAULT ON)
else()
  set(GPCDDP_PYTHON_DEFAULT OFF)
endif()
option(GPCDDP_BUILD_PYTHON "Build the Python package (needs python3-dev and pybind11-dev)"
       ${GPCDDP_PYTHON_DEFAULT})
# Debian's interpreters search <prefix>/lib/python3/dist-packages (prefix /usr/local or /usr).
set(GPCDDP_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the Python package is installed, relative to the prefix")
if(GPCDDP_BUILD_PYTHON)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "GPCDDP_BUILD_PYTHON needs python3-dev and pybind11-dev")
  endif()
  add_subdirectory(python)
endif()

if(GPCDDP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
  if(GPCDDP_BUILD_FUZZERS)
    add_subdirectory(tests/fuzz)
  endif()
endif()

if(GPCDDP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Exported CMake package: find_package(gpcddp) then link gpcddp::uq, ..., gpcddp::gpc
install(EXPORT gpcddpTargets NAMESPACE gpcddp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gpcddp)
configure_package_config_file(cmake/gpcddpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/gpcddpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gpcddp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gpcddpConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gpcddpConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/gpcddpConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gpcddp)
