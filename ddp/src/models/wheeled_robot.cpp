#include "gpcddp/ddp/models/wheeled_robot.hpp"

#include <cmath>
#include <stdexcept>

namespace gpcddp::ddp {

WheeledRobot::WheeledRobot(double dt) : dt_(dt) {
  if (!std::isfinite(dt) || dt <= 0.0)
    throw std::invalid_argument("WheeledRobot: dt must be finite and > 0");
}

void WheeledRobot::step(const ConstVectorRef& x, const ConstVectorRef& u,
                        const ConstVectorRef& zeta, VectorRef xNext) const {
  const double d = zeta[0], rR = zeta[1], rL = zeta[2];
  const double v = 0.5 * (rR * u[0] + rL * u[1]);
  const double omega = (rR * u[0] - rL * u[1]) / (2.0 * d);
  const double theta = x[2];
  xNext[0] = x[0] + v * std::cos(theta) * dt_;
  xNext[1] = x[1] + v * std::sin(theta) * dt_;
  xNext[2] = theta + omega * dt_;
}

void WheeledRobot::stepJacobians(const ConstVectorRef& x, const ConstVectorRef& u,
                                 const ConstVectorRef& zeta, MatrixRef fx, MatrixRef fu,
                                 MatrixRef fzeta) const {
  const double d = zeta[0], rR = zeta[1], rL = zeta[2];
  const double v = 0.5 * (rR * u[0] + rL * u[1]);
  const double omega = (rR * u[0] - rL * u[1]) / (2.0 * d);
  const double c = std::cos(x[2]), s = std::sin(x[2]);
  fx.setIdentity();
  fx(0, 2) = -v * s * dt_;
  fx(1, 2) = v * c * dt_;
  // dv/du = (rR, rL)/2, domega/du = (rR, -rL)/(2d)
  fu(0, 0) = 0.5 * rR * c * dt_;
  fu(0, 1) = 0.5 * rL * c * dt_;
  fu(1, 0) = 0.5 * rR * s * dt_;
  fu(1, 1) = 0.5 * rL * s * dt_;
  fu(2, 0) = rR / (2.0 * d) * dt_;
  fu(2, 1) = -rL / (2.0 * d) * dt_;
  // dv/dzeta = (0, u1/2, u2/2), domega/dzeta = (-omega/d, u1/(2d), -u2/(2d))
  fzeta(0, 0) = 0.0;
  fzeta(0, 1) = 0.5 * u[0] * c * dt_;
  fzeta(0, 2) = 0.5 * u[1] * c * dt_;
  fzeta(1, 0) = 0.0;
  fzeta(1, 1) = 0.5 * u[0] * s * dt_;
  fzeta(1, 2) = 0.5 * u[1] * s * dt_;
  fzeta(2, 0) = -omega / d * dt_;
  fzeta(2, 1) = u[0] / (2.0 * d) * dt_;
  fzeta(2, 2) = -u[1] / (2.0 * d) * dt_;
}

}  // namespace gpcddp::ddp
