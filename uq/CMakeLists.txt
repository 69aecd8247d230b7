gpcddp_add_module(uq
  SOURCES
    src/polynomial_family.cpp
    src/gauss_quadrature.cpp
    src/random_variable.cpp
    src/multi_index_set.cpp
    src/polynomial_basis.cpp
    src/tensor_quadrature.cpp
    src/sparse_quadrature.cpp
    src/nested_rules.cpp
    src/galerkin_projection.cpp
    src/moments.cpp
    src/sobol_indices.cpp
    src/stieltjes.cpp
    src/polynomial_chaos.cpp
  PUBLIC_DEPS Eigen3::Eigen Boost::headers)
