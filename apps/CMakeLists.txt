add_subdirectory(io)

add_library(gpcddp_app_common common/src/usage_error.cpp common/src/stop_signals.cpp)
add_library(gpcddp::app_common ALIAS gpcddp_app_common)
target_include_directories(gpcddp_app_common PUBLIC common/include)
target_link_libraries(gpcddp_app_common PUBLIC gpcddp::h5io PRIVATE CLI11::CLI11 gpcddp_warnings)

# What built a program (versions of gpcddp, the compiler and the libraries), for output files.
add_library(gpcddp_build_info common/src/build_info.cpp)
target_include_directories(gpcddp_build_info PUBLIC common/include PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(gpcddp_build_info PUBLIC gpcddp::h5io PRIVATE Eigen3::Eigen TBB::tbb Boost::headers
                      nlohmann_json::nlohmann_json CLI11::CLI11 gpcddp_warnings)
target_compile_definitions(gpcddp_build_info PRIVATE GPCDDP_VERSION="${PROJECT_VERSION}")

# The experiment layer shared by the experiment programs (model registry, scenario files, runner,
# HDF5 output).
add_library(gpcddp_experiment common/src/model_registry.cpp common/src/gpc_planner.cpp
            common/src/mpc_controllers.cpp common/src/scenario.cpp common/src/experiment.cpp common/src/experiment_writer.cpp
            common/src/experiment_cli.cpp common/src/resource_estimate.cpp
            common/src/progress_bar.cpp common/src/layout_generator.cpp
            common/src/quadrotor_layout_generator.cpp
            common/src/campaign_ranks.cpp)
add_library(gpcddp::experiment ALIAS gpcddp_experiment)
target_link_libraries(gpcddp_experiment PUBLIC gpcddp::gpc gpcddp::mpc gpcddp::montecarlo gpcddp::h5io gpcddp::app_common
                      gpcddp_build_info
                      PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE CLI11::CLI11 gpcddp_warnings)

if(GPCDDP_WITH_MPI)
  target_link_libraries(gpcddp_experiment PUBLIC gpcddp::montecarlo_mpi)
  target_compile_definitions(gpcddp_experiment PUBLIC GPCDDP_HAVE_MPI=1)
endif()

if(GPCDDP_BUILD_FUZZERS)
  target_compile_options(gpcddp_app_common PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(gpcddp_experiment PRIVATE -fsanitize=fuzzer-no-link)
endif()

foreach(app wheeled_robot quadrotor car)
  add_executable(${app} experiments/${app}.cpp)
  target_link_libraries(${app} PRIVATE gpcddp::experiment gpcddp_warnings)
  target_compile_definitions(${app} PRIVATE GPCDDP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

add_executable(uq_quadrature tools/uq_quadrature.cpp)
target_link_libraries(uq_quadrature PRIVATE gpcddp::uq gpcddp::h5io gpcddp::app_common gpcddp_build_info
                      CLI11::CLI11 gpcddp_warnings)
install(TARGETS uq_quadrature RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(gpc_quadrature_study tools/gpc_quadrature_study.cpp)
target_link_libraries(gpc_quadrature_study PRIVATE gpcddp::ddp gpcddp::app_common CLI11::CLI11 gpcddp_warnings)

add_executable(solver_convergence tools/solver_convergence.cpp)
target_link_libraries(solver_convergence PRIVATE gpcddp::experiment CLI11::CLI11 gpcddp_warnings)
install(TARGETS solver_convergence RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(quadrature_comparison tools/quadrature_comparison.cpp)
target_link_libraries(quadrature_comparison PRIVATE gpcddp::experiment nlohmann_json::nlohmann_json
                      CLI11::CLI11 gpcddp_warnings)
target_compile_definitions(quadrature_comparison PRIVATE GPCDDP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(scenario_sweep tools/scenario_sweep.cpp)
target_link_libraries(scenario_sweep PRIVATE gpcddp::experiment nlohmann_json::nlohmann_json
                      CLI11::CLI11 gpcddp_warnings)
target_compile_definitions(scenario_sweep PRIVATE GPCDDP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
install(TARGETS scenario_sweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
