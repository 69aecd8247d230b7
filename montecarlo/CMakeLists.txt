gpcddp_add_module(montecarlo
  SOURCES
    src/order_statistics.cpp
    src/clopper_pearson.cpp
    src/monte_carlo_scaling.cpp
    src/sample_validation.cpp
    src/validation_accumulator.cpp
    src/running_median.cpp
    src/scrambled_sobol.cpp
    src/realization_scheduler.cpp
  PUBLIC_DEPS gpcddp::ddp gpcddp::uq Eigen3::Eigen TBB::tbb)

# Campaigns over MPI ranks (mpi_scheduler.hpp): a separate target, so that the library itself
# never needs MPI.
if(GPCDDP_WITH_MPI)
  gpcddp_add_module(montecarlo_mpi
    SOURCES src/mpi_scheduler.cpp
    PUBLIC_DEPS gpcddp::montecarlo
    PRIVATE_DEPS MPI::MPI_CXX)
endif()
