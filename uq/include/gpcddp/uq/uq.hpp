#pragma once
// Umbrella header of the gpcddp::uq module.
#include "gpcddp/uq/galerkin_projection.hpp"
#include "gpcddp/uq/gauss_quadrature.hpp"
#include "gpcddp/uq/moments.hpp"
#include "gpcddp/uq/multi_index_set.hpp"
#include "gpcddp/uq/polynomial_basis.hpp"
#include "gpcddp/uq/polynomial_family.hpp"
#include "gpcddp/uq/random_variable.hpp"
#include "gpcddp/uq/sobol_indices.hpp"
#include "gpcddp/uq/nested_rules.hpp"
#include "gpcddp/uq/sparse_quadrature.hpp"
#include "gpcddp/uq/stieltjes.hpp"
#include "gpcddp/uq/tensor_quadrature.hpp"
