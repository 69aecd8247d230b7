#include "gpcddp/ddp/models/quadrotor.hpp"

#include <cmath>
#include <stdexcept>

namespace gpcddp::ddp {
namespace {

// Quantities shared by calc() and calcDiff() (computed once by calcWithDiff()).
struct QuadrotorTerms {
  QuadrotorTerms(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta) {
    kd = zeta[0];
    kl = zeta[1];
    sphi = std::sin(x[3]);
    cphi = std::cos(x[3]);
    sth = std::sin(x[4]);
    cth = std::cos(x[4]);
    spsi = std::sin(x[5]);
    cpsi = std::cos(x[5]);
    sumU = u[0] + u[1] + u[2] + u[3];
    liftScale = kl / Quadrotor::kMeanLift;
    dragScale = kd / Quadrotor::kMeanLift;
    thrust = liftScale * sumU;
    tauPhi = Quadrotor::kArm * liftScale * (u[3] - u[1]);
    tauTheta = Quadrotor::kArm * liftScale * (u[2] - u[0]);
    tauPsi = dragScale * (u[0] - u[1] + u[2] - u[3]);
    // R(eta) e_z for ZYX Euler angles
    rez[0] = cpsi * sth * cphi + spsi * sphi;
    rez[1] = spsi * sth * cphi - cpsi * sphi;
    rez[2] = cth * cphi;
  }
  double kd, kl, sphi, cphi, sth, cth, spsi, cpsi, sumU, liftScale, dragScale;
  double thrust, tauPhi, tauTheta, tauPsi;
  double rez[3];
};

// The model's constants, unqualified in the two functions below.
constexpr double kMass = Quadrotor::kMass, kArm = Quadrotor::kArm, kGravity = Quadrotor::kGravity,
                 kLinearDrag = Quadrotor::kLinearDrag, kIxx = Quadrotor::kIxx,
                 kIyy = Quadrotor::kIyy, kIzz = Quadrotor::kIzz, kMeanLift = Quadrotor::kMeanLift;

// x + dt f(x, u; zeta) from the shared terms.
void stepFromTerms(const QuadrotorTerms& t, const ConstVectorRef& x, double dt, VectorRef xNext) {
  const double p = x[9], q = x[10], r = x[11];
  const double tth = t.sth / t.cth;
  double f[12];
  f[0] = x[6];
  f[1] = x[7];
  f[2] = x[8];
  f[3] = p + t.sphi * tth * q + t.cphi * tth * r;
  f[4] = t.cphi * q - t.sphi * r;
  f[5] = (t.sphi * q + t.cphi * r) / t.cth;
  for (int i = 0; i < 3; ++i)
    f[6 + i] = t.thrust / kMass * t.rez[i] - kLinearDrag / kMass * x[6 + i];
  f[8] -= kGravity;
  f[9] = (t.tauPhi - (kIzz - kIyy) * q * r) / kIxx;
  f[10] = (t.tauTheta - (kIxx - kIzz) * p * r) / kIyy;
  f[11] = (t.tauPsi - (kIyy - kIxx) * p * q) / kIzz;
  for (int i = 0; i < 12; ++i) xNext[i] = x[i] + dt * f[i];
}

// df/dx and df/du (what the solvers need) of the Euler step from the shared terms, and df/dzeta;
// each shared by calcDiff() and calcWithDiff().
void stateControlJacobiansFromTerms(const QuadrotorTerms& t, const ConstVectorRef& x, double dt,
                                    MatrixRef fx, MatrixRef fu) {
  const double p = x[9], q = x[10], r = x[11];
  const double tth = t.sth / t.cth, sec2 = 1.0 / (t.cth * t.cth);
  fx.setZero();
  fu.setZero();
  // Continuous-time Jacobian A = df/dx, then fx = I + dt A.
  for (int i = 0; i < 3; ++i) fx(i, 6 + i) = 1.0;
  // Euler-angle rates eta' = W^{-1} nu
  fx(3, 3) = t.cphi * tth * q - t.sphi * tth * r;
  fx(3, 4) = (t.sphi * q + t.cphi * r) * sec2;
  fx(3, 9) = 1.0;
  fx(3, 10) = t.sphi * tth;
  fx(3, 11) = t.cphi * tth;
  fx(4, 3) = -t.sphi * q - t.cphi * r;
  fx(4, 10) = t.cphi;
  fx(4, 11) = -t.sphi;
  fx(5, 3) = (t.cphi * q - t.sphi * r) / t.cth;
  fx(5, 4) = (t.sphi * q + t.cphi * r) * t.sth * sec2;
  fx(5, 10) = t.sphi / t.cth;
  fx(5, 11) = t.cphi / t.cth;
  // Translational acceleration: d(R e_z)/d(phi, theta, psi)
  const double dPhi[3] = {-t.cpsi * t.sth * t.sphi + t.spsi * t.cphi,
                          -t.spsi * t.sth * t.sphi - t.cpsi * t.cphi, -t.cth * t.sphi};
  const double dTheta[3] = {t.cpsi * t.cth * t.cphi, t.spsi * t.cth * t.cphi, -t.sth * t.cphi};
  const double dPsi[3] = {-t.spsi * t.sth * t.cphi + t.cpsi * t.sphi,
                          t.cpsi * t.sth * t.cphi + t.spsi * t.sphi, 0.0};
  const double tm = t.thrust / kMass;
  for (int i = 0; i < 3; ++i) {
    fx(6 + i, 3) = tm * dPhi[i];
    fx(6 + i, 4) = tm * dTheta[i];
    fx(6 + i, 5) = tm * dPsi[i];
    fx(6 + i, 6 + i) = -kLinearDrag / kMass;
    for (int j = 0; j < 4; ++j) fu(6 + i, j) = t.liftScale / kMass * t.rez[i];
  }
  // Body rates: I nu' = tau - nu x I nu
  fx(9, 10) = -(kIzz - kIyy) * r / kIxx;
  fx(9, 11) = -(kIzz - kIyy) * q / kIxx;
  fx(10, 9) = -(kIxx - kIzz) * r / kIyy;
  fx(10, 11) = -(kIxx - kIzz) * p / kIyy;
  fx(11, 9) = -(kIyy - kIxx) * q / kIzz;
  fx(11, 10) = -(kIyy - kIxx) * p / kIzz;
  const double armLift = kArm * t.liftScale;
  fu(9, 1) = -armLift / kIxx;
  fu(9, 3) = armLift / kIxx;
  fu(10, 0) = -armLift / kIyy;
  fu(10, 2) = armLift / kIyy;
  fu(11, 0) = t.dragScale / kIzz;
  fu(11, 1) = -t.dragScale / kIzz;
  fu(11, 2) = t.dragScale / kIzz;
  fu(11, 3) = -t.dragScale / kIzz;
  // Discretize.
  fx *= dt;
  fx.diagonal().array() += 1.0;
  fu *= dt;
}

void parameterJacobianFromTerms(const QuadrotorTerms& t, const ConstVectorRef& u, double dt,
                                MatrixRef fzeta) {
  fzeta.setZero();
  for (int i = 0; i < 3; ++i) fzeta(6 + i, 1) = t.sumU / (kMeanLift * kMass) * t.rez[i];
  fzeta(9, 1) = kArm * (u[3] - u[1]) / (kMeanLift * kIxx);
  fzeta(10, 1) = kArm * (u[2] - u[0]) / (kMeanLift * kIyy);
  fzeta(11, 0) = (u[0] - u[1] + u[2] - u[3]) / (kMeanLift * kIzz);
  fzeta *= dt;
}

}  // namespace

Quadrotor::Quadrotor(double dt) : dt_(dt) {
  if (!std::isfinite(dt) || dt <= 0.0)
    throw std::invalid_argument("Quadrotor: dt must be finite and > 0");
}

std::vector<std::string> Quadrotor::stateUnits() const {
  return {"m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s"};
}

std::vector<std::string> Quadrotor::stateNames() const {
  return {"x", "y", "z", "phi", "theta", "psi", "xdot", "ydot", "zdot", "p", "q", "r"};
}

void Quadrotor::calc(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta,
                     VectorRef xNext) const {
  stepFromTerms(QuadrotorTerms(x, u, zeta), x, dt_, xNext);
}

void Quadrotor::calcDiff(const ConstVectorRef& x, const ConstVectorRef& u,
                         const ConstVectorRef& zeta, MatrixRef fx, MatrixRef fu,
                         MatrixRef fzeta) const {
  const QuadrotorTerms t(x, u, zeta);
  stateControlJacobiansFromTerms(t, x, dt_, fx, fu);
  if (fzeta.size() > 0) parameterJacobianFromTerms(t, u, dt_, fzeta);  // optional
}

void Quadrotor::calcWithDiff(const ConstVectorRef& x, const ConstVectorRef& u,
                             const ConstVectorRef& zeta, VectorRef xNext, MatrixRef fx,
                             MatrixRef fu) const {
  const QuadrotorTerms t(x, u, zeta);
  stepFromTerms(t, x, dt_, xNext);
  stateControlJacobiansFromTerms(t, x, dt_, fx, fu);
}

void Quadrotor::calcHessianProduct(const ConstVectorRef& x, const ConstVectorRef& u,
                                   const ConstVectorRef& zeta, const ConstVectorRef& w,
                                   MatrixRef Hxx, MatrixRef Hux, MatrixRef Huu) const {
  const QuadrotorTerms t(x, u, zeta);
  constexpr int phi = 3, theta = 4, psi = 5, p = 9, q = 10, r = 11;
  const double qr = x[q], rr = x[r];
  const double a = t.sphi * qr + t.cphi * rr, b = t.cphi * qr - t.sphi * rr;
  const double tth = t.sth / t.cth, sec = 1.0 / t.cth, sec2 = sec * sec;
  Hxx.setZero();
  Hux.setZero();
  Huu.setZero();  // f is linear in u
  // Adds v to entry (i, j) of the symmetric Hxx (and to (j, i)).
  auto add = [&](int i, int j, double v) {
    Hxx(i, j) += v;
    if (i != j) Hxx(j, i) += v;
  };
  // Euler-angle rates: f3 = p + tan(theta) a, f4 = b, f5 = a / cos(theta), with
  // a = sin(phi) q + cos(phi) r, b = da/dphi, db/dphi = -a.
  const double w3 = w[3], w4 = w[4], w5 = w[5];
  add(phi, phi, -w3 * tth * a - w4 * b - w5 * a * sec);
  add(phi, theta, w3 * sec2 * b + w5 * b * sec * tth);
  add(phi, q, w3 * t.cphi * tth - w4 * t.sphi + w5 * t.cphi * sec);
  add(phi, r, -w3 * t.sphi * tth - w4 * t.cphi - w5 * t.sphi * sec);
  add(theta, theta, w3 * 2.0 * sec2 * tth * a + w5 * a * sec * (tth * tth + sec2));
  add(theta, q, w3 * sec2 * t.sphi + w5 * t.sphi * sec * tth);
  add(theta, r, w3 * sec2 * t.cphi + w5 * t.cphi * sec * tth);
  // Translation: f_{6+i} = (T / m) (R e_z)_i, T = (k_l / mean k_l) sum u.
  const double sphi = t.sphi, cphi = t.cphi, sth = t.sth, cth = t.cth, spsi = t.spsi, cpsi = t.cpsi;
  // First derivatives of R e_z by (phi, theta, psi), rows i = 0..2.
  const double d1[3][3] = {
      {-cpsi * sth * sphi + spsi * cphi, cpsi * cth * cphi, -spsi * sth * cphi + cpsi * sphi},
      {-spsi * sth * sphi - cpsi * cphi, spsi * cth * cphi, cpsi * sth * cphi + spsi * sphi},
      {-cth * sphi, -sth * cphi, 0.0}};
  // Second derivatives: (phi phi, theta theta, psi psi, phi theta, phi psi, theta psi).
  const double d2[3][6] = {{-t.rez[0], -cpsi * sth * cphi, -t.rez[0], -cpsi * cth * sphi,
                            spsi * sth * sphi + cpsi * cphi, -spsi * cth * cphi},
                           {-t.rez[1], -spsi * sth * cphi, -t.rez[1], -spsi * cth * sphi,
                            -cpsi * sth * sphi + spsi * cphi, cpsi * cth * cphi},
                           {-cth * cphi, -cth * cphi, 0.0, sth * sphi, 0.0, 0.0}};
  const double tm = t.thrust / kMass, lm = t.liftScale / kMass;
  for (int i = 0; i < 3; ++i) {
    const double wi = w[6 + i];
    add(phi, phi, wi * tm * d2[i][0]);
    add(theta, theta, wi * tm * d2[i][1]);
    add(psi, psi, wi * tm * d2[i][2]);
    add(phi, theta, wi * tm * d2[i][3]);
    add(phi, psi, wi * tm * d2[i][4]);
    add(theta, psi, wi * tm * d2[i][5]);
    for (int angle = 0; angle < 3; ++angle)
      for (int j = 0; j < kControls; ++j) Hux(j, phi + angle) += wi * lm * d1[i][angle];
  }
  // Body rates: the gyroscopic products q r, p r, p q.
  add(q, r, -w[9] * (kIzz - kIyy) / kIxx);
  add(p, r, -w[10] * (kIxx - kIzz) / kIyy);
  add(p, q, -w[11] * (kIyy - kIxx) / kIzz);
  Hxx *= dt_;
  Hux *= dt_;
}

}  // namespace gpcddp::ddp
