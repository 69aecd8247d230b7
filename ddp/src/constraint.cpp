#include "gpcddp/ddp/constraint.hpp"

namespace gpcddp::ddp {

ConstraintData::ConstraintData(int count, int n, int m)
    : g(VectorXd::Zero(count)),
      gx(MatrixXd::Zero(count, n)),
      gu(MatrixXd::Zero(count, m)),
      gxx(count, MatrixXd::Zero(n, n)),
      guu(count, MatrixXd::Zero(m, m)),
      gux(count, MatrixXd::Zero(m, n)) {}

std::unique_ptr<ConstraintData> evaluateConstraint(const Constraint& constraint, int k,
                                                   const ConstVectorRef& x,
                                                   const ConstVectorRef& u) {
  auto data = constraint.createData(static_cast<int>(x.size()), static_cast<int>(u.size()));
  constraint.calc(*data, k, x, u);
  constraint.calcDiff(*data, k, x, u);
  return data;
}

VectorXd constraintValues(const Constraint& constraint, int k, const ConstVectorRef& x,
                          const ConstVectorRef& u) {
  auto data = constraint.createData(static_cast<int>(x.size()), static_cast<int>(u.size()));
  constraint.calc(*data, k, x, u);
  return data->g;
}

}  // namespace gpcddp::ddp
