gpcddp_add_module(montecarlo
  SOURCES
    src/order_statistics.cpp
    src/clopper_pearson.cpp
    src/monte_carlo_scaling.cpp
    src/sample_validation.cpp
    src/validation_accumulator.cpp
    src/running_median.cpp
    src/scrambled_sobol.cpp
  PUBLIC_DEPS gpcddp::ddp gpcddp::uq Eigen3::Eigen TBB::tbb)
