gpcddp_add_module(mpc
  SOURCES
    src/gpc_planner.cpp
    src/receding_horizon.cpp
  PUBLIC_DEPS gpcddp::montecarlo gpcddp::ddp gpcddp::uq)
