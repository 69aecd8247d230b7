gpcddp_add_module(mpc
  SOURCES
    src/guide_path.cpp
    src/plan_selection.cpp
    src/receding_horizon_controller.cpp
  PUBLIC_DEPS gpcddp::ddp)
