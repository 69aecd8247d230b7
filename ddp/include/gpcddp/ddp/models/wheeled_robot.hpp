#pragma once
// Differential wheeled robot of the paper (Section IV-A), explicit Euler with step dt:
//   state x = (x [m], y [m], theta [rad]),  control u = (phidot_R, phidot_L) [rad/s],
//   parameters zeta = (d [m] tread half-width as in the paper's omega, r_R [m], r_L [m]),
//   v = (r_R u_1 + r_L u_2) / 2,  omega = (r_R u_1 - r_L u_2) / (2 d),
//   x+ = x + v cos(theta) dt,  y+ = y + v sin(theta) dt,  theta+ = theta + omega dt.

#include "gpcddp/ddp/parametric_model.hpp"

namespace gpcddp::ddp {

class WheeledRobot final : public ParametricModel {
 public:
  static constexpr int kStates = 3, kControls = 2, kParameters = 3;

  /// dt > 0 [s]; throws std::invalid_argument otherwise.
  explicit WheeledRobot(double dt);

  int stateSize() const override { return kStates; }
  int controlSize() const override { return kControls; }
  int parameterSize() const override { return kParameters; }
  std::vector<std::string> parameterNames() const override { return {"d", "r_R", "r_L"}; }
  /// Lengths from a nanometre to a thousand kilometres: omega = r u / (2 d) stays finite in its
  /// squares over any horizon (a wheel base of 1e-200 m overflowed the covariances).
  ParameterDomain parameterDomain(int) const override { return {1e-9, 1e6}; }
  std::vector<std::string> stateNames() const override { return {"x", "y", "theta"}; }
  std::vector<std::string> controlNames() const override { return {"phidot_R", "phidot_L"}; }
  std::vector<std::string> stateUnits() const override { return {"m", "m", "rad"}; }
  std::vector<std::string> controlUnits() const override { return {"rad/s", "rad/s"}; }
  std::vector<std::string> parameterUnits() const override { return {"m", "m", "m"}; }
  double dt() const { return dt_; }
  /// |v| = |r_R u_1 + r_L u_2| / 2 at its largest over the control box.
  double maxSpeed(const ConstVectorRef& zeta, const ConstVectorRef& lower,
                  const ConstVectorRef& upper) const override;

  void calc(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta,
            VectorRef xNext) const override;
  void calcDiff(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta,
                MatrixRef fx, MatrixRef fu, MatrixRef fzeta) const override;
  void calcWithDiff(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta,
                    VectorRef xNext, MatrixRef fx, MatrixRef fu) const override;
  bool hasHessianProduct() const override { return true; }
  void calcHessianProduct(const ConstVectorRef& x, const ConstVectorRef& u,
                          const ConstVectorRef& zeta, const ConstVectorRef& w, MatrixRef Hxx,
                          MatrixRef Hux, MatrixRef Huu) const override;

 private:
  double dt_;
};

}  // namespace gpcddp::ddp
