gpcddp_add_module(mpc
  SOURCES
    src/gpc_planner.cpp
    src/guide_path.cpp
    src/plan_selection.cpp
    src/receding_horizon.cpp
  PUBLIC_DEPS gpcddp::montecarlo gpcddp::ddp gpcddp::uq)
