#include "gpcddp/ddp/constraint.hpp"

namespace gpcddp::ddp {

ConstraintDerivatives::ConstraintDerivatives(int count, int n, int m)
    : gx(MatrixXd::Zero(count, n)),
      gu(MatrixXd::Zero(count, m)),
      gxx(count, MatrixXd::Zero(n, n)),
      guu(count, MatrixXd::Zero(m, m)),
      gux(count, MatrixXd::Zero(m, n)) {}

}  // namespace gpcddp::ddp
