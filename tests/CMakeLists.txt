include(GoogleTest)

# gpcddp_add_test(name SOURCES ... LIBS ...): one GoogleTest executable, its tests found by ctest.
# COST (optional): a relative run time; ctest starts the costliest tests first, so that the long
# ones overlap the many short ones under -j.
function(gpcddp_add_test name)
  cmake_parse_arguments(ARG "" "COST" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main gpcddp_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gpcddp_precompile(${name} <gtest/gtest.h>)
  if(NOT ARG_COST)
    set(ARG_COST 1)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES COST ${ARG_COST})
endfunction()

gpcddp_add_test(test_uq
  SOURCES uq/test_polynomial_family.cpp uq/test_gauss_quadrature.cpp uq/test_basis.cpp
          uq/test_projection_moments.cpp uq/test_random_variable.cpp
          uq/test_readme_example.cpp uq/test_gauss_quadrature_large_n.cpp uq/test_sobol_indices.cpp
          uq/test_sparse_quadrature.cpp uq/test_stieltjes_families.cpp uq/test_polynomial_chaos.cpp
  LIBS gpcddp::uq)

gpcddp_add_test(test_ddp
  SOURCES ddp/test_models.cpp ddp/test_box_qp.cpp ddp/test_lq.cpp ddp/test_nonlinear.cpp
          ddp/test_gpc_dynamics.cpp ddp/test_gpc_propagation.cpp ddp/test_chance_constraint.cpp
          ddp/test_gpc_cddp.cpp ddp/test_jacobian_blocks.cpp
          ddp/test_block_backward_pass.cpp ddp/test_solver_work.cpp
          ddp/test_quadratic_tracking_cost.cpp ddp/test_solver_first_order.cpp
          ddp/test_readme_gpc_cddp.cpp ddp/test_deterministic_constraints.cpp
          ddp/test_solver_options.cpp ddp/test_numdiff_model.cpp
  LIBS gpcddp::ddp COST 10)

# Counts heap allocations with a replaced global operator new: its own executable.
gpcddp_add_test(test_ddp_allocations SOURCES ddp/test_allocations.cpp LIBS gpcddp::ddp)

if(GPCDDP_BUILD_APPS)
  gpcddp_add_test(test_apps_io
    SOURCES apps/test_h5io.cpp apps/test_temporary_file.cpp apps/test_uq_quadrature_tool.cpp
    LIBS gpcddp::uq gpcddp::h5io)
  target_compile_definitions(test_apps_io PRIVATE
    GPCDDP_UQ_QUADRATURE_PATH="$<TARGET_FILE:uq_quadrature>")
  add_dependencies(test_apps_io uq_quadrature)

  gpcddp_add_test(test_experiment_apps SOURCES apps/test_experiment_apps.cpp
                  apps/test_mpi_campaigns.cpp apps/test_hdf5_units.cpp
                  LIBS gpcddp::ddp gpcddp::montecarlo gpcddp::h5io nlohmann_json::nlohmann_json
                  COST 100)
  target_compile_definitions(test_experiment_apps PRIVATE
    GPCDDP_WHEELED_ROBOT_PATH="$<TARGET_FILE:wheeled_robot>"
    GPCDDP_QUADROTOR_PATH="$<TARGET_FILE:quadrotor>"
    GPCDDP_SCENARIO_SWEEP_PATH="$<TARGET_FILE:scenario_sweep>"
    GPCDDP_UQ_QUADRATURE_PATH="$<TARGET_FILE:uq_quadrature>"
    GPCDDP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_dependencies(test_experiment_apps wheeled_robot quadrotor scenario_sweep uq_quadrature)
  if(GPCDDP_WITH_MPI)
    target_compile_definitions(test_experiment_apps PRIVATE GPCDDP_MPIRUN="${MPIEXEC_EXECUTABLE}")
  endif()

  # Faults from outside with real processes: planted links, an output name taken meanwhile,
  # file-size limits, a full stdout, signals at the start.
  gpcddp_add_test(test_app_faults SOURCES apps/test_temporary_files.cpp apps/test_fault_exits.cpp
                  apps/test_early_signals.cpp
                  LIBS gpcddp::h5io nlohmann_json::nlohmann_json COST 20)
  target_compile_definitions(test_app_faults PRIVATE
    GPCDDP_WHEELED_ROBOT_PATH="$<TARGET_FILE:wheeled_robot>"
    GPCDDP_QUADROTOR_PATH="$<TARGET_FILE:quadrotor>"
    GPCDDP_CAR_PATH="$<TARGET_FILE:car>"
    GPCDDP_SCENARIO_SWEEP_PATH="$<TARGET_FILE:scenario_sweep>"
    GPCDDP_UQ_QUADRATURE_PATH="$<TARGET_FILE:uq_quadrature>"
    GPCDDP_SOLVER_CONVERGENCE_PATH="$<TARGET_FILE:solver_convergence>"
    GPCDDP_GPC_QUADRATURE_STUDY_PATH="$<TARGET_FILE:gpc_quadrature_study>"
    GPCDDP_QUADRATURE_COMPARISON_PATH="$<TARGET_FILE:quadrature_comparison>"
    GPCDDP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_dependencies(test_app_faults wheeled_robot quadrotor car scenario_sweep uq_quadrature
                   solver_convergence gpc_quadrature_study quadrature_comparison)

  gpcddp_add_test(test_own_model SOURCES apps/test_own_model_car.cpp
                  LIBS gpcddp::experiment COST 20)
  target_include_directories(test_own_model PRIVATE ${PROJECT_SOURCE_DIR}/apps/experiments)
  target_compile_definitions(test_own_model PRIVATE
    GPCDDP_CAR_PATH="$<TARGET_FILE:car>"
    GPCDDP_WHEELED_ROBOT_PATH="$<TARGET_FILE:wheeled_robot>"
    GPCDDP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_dependencies(test_own_model car wheeled_robot)

  gpcddp_add_test(test_app_layer SOURCES apps/test_fuzz_regressions.cpp apps/test_progress_bar.cpp
                  apps/test_layout_generator.cpp apps/test_scenario_schema.cpp
                  apps/test_command_line_text.cpp apps/test_gpc_validity.cpp
                  apps/test_uncertain_initial_state.cpp apps/test_bench_cases.cpp
                  LIBS gpcddp::experiment nlohmann_json::nlohmann_json)
  target_compile_definitions(test_app_layer PRIVATE
    GPCDDP_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz"
    GPCDDP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()

# The consumer is built without sanitizer flags, so it cannot link a sanitized install.
if(NOT GPCDDP_SANITIZE)
add_test(NAME install_and_find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_BINARY_DIR}/consumer_test
          -DDOCS=${PROJECT_SOURCE_DIR}/docs/library.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
endif()

gpcddp_add_test(test_montecarlo
  SOURCES montecarlo/test_montecarlo.cpp montecarlo/test_streaming_statistics.cpp
          montecarlo/test_scrambled_sobol.cpp
  LIBS gpcddp::montecarlo)

# The library's receding horizon and gPC MPC, on the library API only (no apps).
gpcddp_add_test(test_mpc SOURCES mpc/test_mpc.cpp mpc/test_guide_path.cpp
                mpc/test_receding_horizon_controller.cpp gpc/test_gpc_problem.cpp
                LIBS gpcddp::gpc gpcddp::montecarlo)

# The Python package's tests (pytest, Debian's python3-pytest), on the package in the build tree.
if(GPCDDP_BUILD_PYTHON)
  add_test(NAME python_package
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_package PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMP_NUM_THREADS=1")
endif()
if(GPCDDP_BUILD_PYTHON)
  add_test(NAME example_uq_six_inputs
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/uq_six_inputs.py)
  set_tests_properties(example_uq_six_inputs PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
