gpcddp_add_module(gpc
  SOURCES
    src/gpc_problem.cpp
    src/gpc_planner.cpp
    src/measurement_noise.cpp
    src/gpc_mpc_controller.cpp
  PUBLIC_DEPS gpcddp::mpc gpcddp::ddp)
