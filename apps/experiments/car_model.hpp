#pragma once
// A car with uncertain mass and drag: the worked example of docs/own_model.md, written as a user
// of the library writes a model (public API only, one header). Kinematic car driven by a
// traction force along its heading and steered by the path's curvature, explicit Euler with
// step dt:
//   state x = (p_x [m], p_y [m], theta [rad], v [m/s]),
//   control u = (F [N] traction force, kappa [1/m] curvature of the path),
//   parameters zeta = (m [kg] mass, b [N s/m] viscous drag),
//   p_x+ = p_x + dt v cos(theta),   p_y+ = p_y + dt v sin(theta),
//   theta+ = theta + dt v kappa,     v+ = v + dt (F - b v) / m.
// The mass scales how the force accelerates, the drag how the speed decays: both move where the
// car is along its path, which is what the chance constraints must cover.

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpcddp/apps/model_registry.hpp"
#include "gpcddp/ddp/parametric_model.hpp"

namespace car_example {

using gpcddp::ddp::ConstVectorRef;
using gpcddp::ddp::MatrixRef;
using gpcddp::ddp::VectorRef;

class Car final : public gpcddp::ddp::ParametricModel {
 public:
  /// dt > 0 [s]; throws std::invalid_argument otherwise (the scenario reader reports it).
  explicit Car(double dt) : dt_(dt) {
    if (!std::isfinite(dt) || dt <= 0.0)
      throw std::invalid_argument("Car: dt must be finite and > 0");
  }

  int stateSize() const override { return 4; }
  int controlSize() const override { return 2; }
  int parameterSize() const override { return 2; }
  std::vector<std::string> stateNames() const override { return {"x", "y", "theta", "v"}; }
  std::vector<std::string> controlNames() const override { return {"F", "kappa"}; }
  std::vector<std::string> parameterNames() const override { return {"m", "b"}; }
  std::vector<std::string> stateUnits() const override { return {"m", "m", "rad", "m/s"}; }
  std::vector<std::string> controlUnits() const override { return {"N", "1/m"}; }
  std::vector<std::string> parameterUnits() const override { return {"kg", "N s/m"}; }
  /// A mass from a gram to a thousand tonnes, a drag from 0 (exclusive) to 10^6 N s/m: the
  /// scenario reader refuses a distribution whose quadrature nodes leave these.
  gpcddp::ddp::ParameterDomain parameterDomain(int i) const override {
    return i == 0 ? gpcddp::ddp::ParameterDomain{1e-3, 1e6}
                  : gpcddp::ddp::ParameterDomain{0.0, 1e6};
  }

  void calc(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta,
            VectorRef xNext) const override {
    const double c = std::cos(x[2]), s = std::sin(x[2]), v = x[3];
    xNext[0] = x[0] + dt_ * v * c;
    xNext[1] = x[1] + dt_ * v * s;
    xNext[2] = x[2] + dt_ * v * u[1];
    xNext[3] = v + dt_ * (u[0] - zeta[1] * v) / zeta[0];
  }

  // Every entry of fx and fu is written (zeros included: the solver reuses the memory); fzeta
  // only when the caller asks for it (non-empty).
  void calcDiff(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta,
                MatrixRef fx, MatrixRef fu, MatrixRef fzeta) const override {
    const double c = std::cos(x[2]), s = std::sin(x[2]), v = x[3];
    const double mass = zeta[0], drag = zeta[1];
    fx.setIdentity();
    fx(0, 2) = -dt_ * v * s;
    fx(0, 3) = dt_ * c;
    fx(1, 2) = dt_ * v * c;
    fx(1, 3) = dt_ * s;
    fx(2, 3) = dt_ * u[1];
    fx(3, 3) = 1.0 - dt_ * drag / mass;
    fu.setZero();
    fu(2, 1) = dt_ * v;
    fu(3, 0) = dt_ / mass;
    if (fzeta.size() == 0) return;
    fzeta.setZero();
    fzeta(3, 0) = -dt_ * (u[0] - drag * v) / (mass * mass);
    fzeta(3, 1) = -dt_ * v / mass;
  }

  // Second derivatives contracted with w: the products v cos(theta), v sin(theta) (in theta and
  // v) and v kappa (in v and kappa); v+ is linear in (x, u) for fixed parameters.
  bool hasHessianProduct() const override { return true; }
  void calcHessianProduct(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef&,
                          const ConstVectorRef& w, MatrixRef Hxx, MatrixRef Hux,
                          MatrixRef Huu) const override {
    const double c = std::cos(x[2]), s = std::sin(x[2]), v = x[3];
    Hxx.setZero();
    Hxx(2, 2) = -dt_ * v * (w[0] * c + w[1] * s);
    Hxx(2, 3) = Hxx(3, 2) = dt_ * (-w[0] * s + w[1] * c);
    Hux.setZero();
    Hux(1, 3) = dt_ * w[2];
    Huu.setZero();
  }

 private:
  double dt_;
};

/// The registry entry: scenario files name the model "car"; its position is (p_x, p_y).
inline gpcddp::apps::ModelEntry carModelEntry() {
  return {"car", [](double dt) { return std::make_shared<const Car>(dt); }, {0, 1}};
}

}  // namespace car_example
