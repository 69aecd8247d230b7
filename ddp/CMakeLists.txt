gpcddp_add_module(ddp
  SOURCES
    src/parametric_model.cpp
    src/linear_dynamics.cpp
    src/quadratic_tracking_cost.cpp
    src/constraint.cpp
    src/ball_obstacle_constraint.cpp
    src/problem.cpp
    src/box_qp.cpp
    src/solver_result.cpp
    src/constrained_ddp_solver.cpp
    src/models/wheeled_robot.cpp
    src/models/quadrotor.cpp
  PUBLIC_DEPS Eigen3::Eigen TBB::tbb)
