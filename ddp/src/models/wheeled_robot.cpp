#include "gpcddp/ddp/models/wheeled_robot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gpcddp::ddp {

namespace {

// Quantities shared by calc() and calcDiff() (computed once by calcWithDiff()).
struct RobotTerms {
  RobotTerms(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta)
      : d(zeta[0]),
        rR(zeta[1]),
        rL(zeta[2]),
        v(0.5 * (rR * u[0] + rL * u[1])),
        omega((rR * u[0] - rL * u[1]) / (2.0 * d)),
        c(std::cos(x[2])),
        s(std::sin(x[2])) {}
  double d, rR, rL, v, omega, c, s;
};

void stepFromTerms(const RobotTerms& t, const ConstVectorRef& x, double dt, VectorRef xNext) {
  xNext[0] = x[0] + t.v * t.c * dt;
  xNext[1] = x[1] + t.v * t.s * dt;
  xNext[2] = x[2] + t.omega * dt;
}

// df/dx and df/du (what the solvers need), and df/dzeta, each shared by calcDiff() and
// calcWithDiff().
void stateControlJacobiansFromTerms(const RobotTerms& t, double dt, MatrixRef fx, MatrixRef fu) {
  const double d = t.d, rR = t.rR, rL = t.rL, v = t.v, c = t.c, s = t.s;
  // Entry by entry (setIdentity on a run-time sized Ref loops over the 3 x 3 generically).
  fx(0, 0) = 1.0;
  fx(1, 0) = 0.0;
  fx(2, 0) = 0.0;
  fx(0, 1) = 0.0;
  fx(1, 1) = 1.0;
  fx(2, 1) = 0.0;
  fx(0, 2) = -v * s * dt;
  fx(1, 2) = v * c * dt;
  fx(2, 2) = 1.0;
  // dv/du = (rR, rL)/2, domega/du = (rR, -rL)/(2d)
  fu(0, 0) = 0.5 * rR * c * dt;
  fu(0, 1) = 0.5 * rL * c * dt;
  fu(1, 0) = 0.5 * rR * s * dt;
  fu(1, 1) = 0.5 * rL * s * dt;
  fu(2, 0) = rR / (2.0 * d) * dt;
  fu(2, 1) = -rL / (2.0 * d) * dt;
}

void parameterJacobianFromTerms(const RobotTerms& t, const ConstVectorRef& u, double dt,
                                MatrixRef fzeta) {
  const double d = t.d, omega = t.omega, c = t.c, s = t.s;
  // dv/dzeta = (0, u1/2, u2/2), domega/dzeta = (-omega/d, u1/(2d), -u2/(2d))
  fzeta(0, 0) = 0.0;
  fzeta(0, 1) = 0.5 * u[0] * c * dt;
  fzeta(0, 2) = 0.5 * u[1] * c * dt;
  fzeta(1, 0) = 0.0;
  fzeta(1, 1) = 0.5 * u[0] * s * dt;
  fzeta(1, 2) = 0.5 * u[1] * s * dt;
  fzeta(2, 0) = -omega / d * dt;
  fzeta(2, 1) = u[0] / (2.0 * d) * dt;
  fzeta(2, 2) = -u[1] / (2.0 * d) * dt;
}

}  // namespace

WheeledRobot::WheeledRobot(double dt) : dt_(dt) {
  if (!std::isfinite(dt) || dt <= 0.0)
    throw std::invalid_argument("WheeledRobot: dt must be finite and > 0");
}

double WheeledRobot::maxSpeed(const ConstVectorRef& zeta, const ConstVectorRef& lower,
                              const ConstVectorRef& upper) const {
  const double rR = std::abs(zeta[1]), rL = std::abs(zeta[2]);
  const double uR = std::max(std::abs(lower[0]), std::abs(upper[0]));
  const double uL = std::max(std::abs(lower[1]), std::abs(upper[1]));
  return 0.5 * (rR * uR + rL * uL);
}

void WheeledRobot::calc(const ConstVectorRef& x, const ConstVectorRef& u,
                        const ConstVectorRef& zeta, VectorRef xNext) const {
  stepFromTerms(RobotTerms(x, u, zeta), x, dt_, xNext);
}

void WheeledRobot::calcDiff(const ConstVectorRef& x, const ConstVectorRef& u,
                            const ConstVectorRef& zeta, MatrixRef fx, MatrixRef fu,
                            MatrixRef fzeta) const {
  const RobotTerms t(x, u, zeta);
  stateControlJacobiansFromTerms(t, dt_, fx, fu);
  if (fzeta.size() > 0) parameterJacobianFromTerms(t, u, dt_, fzeta);  // optional
}

void WheeledRobot::calcWithDiff(const ConstVectorRef& x, const ConstVectorRef& u,
                                const ConstVectorRef& zeta, VectorRef xNext, MatrixRef fx,
                                MatrixRef fu) const {
  const RobotTerms t(x, u, zeta);
  stepFromTerms(t, x, dt_, xNext);
  stateControlJacobiansFromTerms(t, dt_, fx, fu);
}

void WheeledRobot::calcHessianProduct(const ConstVectorRef& x, const ConstVectorRef& u,
                                      const ConstVectorRef& zeta, const ConstVectorRef& w,
                                      MatrixRef Hxx, MatrixRef Hux, MatrixRef Huu) const {
  // Only x+ = x + v cos(theta) dt and y+ = y + v sin(theta) dt are nonlinear: in theta (twice)
  // and in theta and u (v is linear in u); nothing is quadratic in u.
  const RobotTerms t(x, u, zeta);
  const double along = w[0] * t.c + w[1] * t.s;    // d/dtheta of (w0 cos + w1 sin), negated
  const double across = -w[0] * t.s + w[1] * t.c;  // d/dtheta of (w0 cos + w1 sin)
  Hxx.setZero();
  Hxx(2, 2) = -t.v * along * dt_;
  Hux.setZero();
  Hux(0, 2) = 0.5 * t.rR * across * dt_;
  Hux(1, 2) = 0.5 * t.rL * across * dt_;
  Huu.setZero();
}

}  // namespace gpcddp::ddp
