add_executable(bench_uq bench_uq.cpp)
target_link_libraries(bench_uq PRIVATE gpcddp::uq benchmark::benchmark gpcddp_warnings)
add_executable(bench_ddp bench_ddp.cpp)
target_link_libraries(bench_ddp PRIVATE gpcddp::ddp benchmark::benchmark gpcddp_warnings)
add_executable(bench_montecarlo bench_montecarlo.cpp)
target_link_libraries(bench_montecarlo PRIVATE gpcddp::montecarlo benchmark::benchmark gpcddp_warnings)

# IPOPT baseline (benchmark only; the library never depends on IPOPT): Debian's
# coinor-libipopt-dev, found with pkg-config.
if(GPCDDP_BUILD_IPOPT_BASELINE)
  if(NOT GPCDDP_BUILD_APPS)
    message(FATAL_ERROR "GPCDDP_BUILD_IPOPT_BASELINE needs GPCDDP_BUILD_APPS (scenario files)")
  endif()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
  add_executable(ipopt_vs_gpc_cddp ipopt_vs_gpc_cddp.cpp ipopt/transcribed_ocp.cpp)
  target_include_directories(ipopt_vs_gpc_cddp PRIVATE ipopt)
  target_link_libraries(ipopt_vs_gpc_cddp PRIVATE gpcddp::experiment PkgConfig::IPOPT
                        nlohmann_json::nlohmann_json CLI11::CLI11 gpcddp_warnings)
  target_compile_definitions(ipopt_vs_gpc_cddp PRIVATE GPCDDP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()

# The receding-horizon benchmarks on the library's API (the scenarios' set-ups written out in
# gpc_mpc_cases.hpp).
add_executable(bench_mpc bench_mpc.cpp)
target_link_libraries(bench_mpc PRIVATE gpcddp::gpc gpcddp::montecarlo benchmark::benchmark
                      gpcddp_warnings)

# The stress suite's layouts are generated from the scenario file by the apps' experiment layer.
if(GPCDDP_BUILD_APPS)
  add_executable(bench_mpc_suite bench_mpc_suite.cpp)
  target_link_libraries(bench_mpc_suite PRIVATE gpcddp::experiment benchmark::benchmark
                        gpcddp_warnings)
  target_compile_definitions(bench_mpc_suite PRIVATE GPCDDP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()
