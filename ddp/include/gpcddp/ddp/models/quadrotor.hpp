#pragma once
// Quadrotor of Luukkonen (2011), "Modelling and control of quadcopter", explicit Euler with dt.
//
// State (12): position (x, y, z) [m] in the inertial frame (z up), Euler angles
// (phi, theta, psi) [rad] (roll, pitch, yaw; ZYX), linear velocity (xdot, ydot, zdot) [m/s] in
// the inertial frame, body angular rates (p, q, r) [rad/s].
// Control (4): rotor forces u_i [N] *at the nominal lift coefficient*: rotor i spins at
// omega_i^2 = u_i / mean_k_l, so its thrust is (k_l / mean_k_l) u_i and its drag torque
// (k_d / mean_k_l) u_i. With k_l at its mean, u_i is the thrust; bounds 0 <= u_i <= 3 N.
// Parameters zeta = (k_d [N m s^2], k_l [N s^2]): drag and lift coefficients.
// "+" configuration (rotors 1, 3 on the x axis, 2, 4 on the y axis; 1 and 3 spin one way):
//   T = k_l/mu sum u_i,  tau_phi = l k_l/mu (u_4 - u_2),  tau_theta = l k_l/mu (u_3 - u_1),
//   tau_psi = k_d/mu (u_1 - u_2 + u_3 - u_4).
// Dynamics: xi'' = -g e_z + (T/m) R(eta) e_z - (A/m) xi',  eta' = W(eta)^{-1} nu,
//   I nu' = tau - nu x (I nu). The rotor gyroscopic term (I_r) is omitted: it needs the signed
//   rotor speeds sqrt(u_i/mu), which are not differentiable at u_i = 0.
// Constants: m = 0.468 kg, l = 0.225 m, I = diag(4.856e-3, 4.856e-3, 8.801e-3) kg m^2,
// A = 0.25 kg/s (linear drag, each axis), g = 9.81 m/s^2; means k_d = 1.140e-7, k_l = 2.980e-6.

#include "gpcddp/ddp/parametric_model.hpp"

namespace gpcddp::ddp {

class Quadrotor final : public ParametricModel {
 public:
  static constexpr int kStates = 12, kControls = 4, kParameters = 2;
  static constexpr double kMass = 0.468, kArm = 0.225, kGravity = 9.81, kLinearDrag = 0.25;
  static constexpr double kIxx = 4.856e-3, kIyy = 4.856e-3, kIzz = 8.801e-3;
  static constexpr double kMeanDrag = 1.140e-7, kMeanLift = 2.980e-6;

  explicit Quadrotor(double dt);

  int stateSize() const override { return kStates; }
  int controlSize() const override { return kControls; }
  int parameterSize() const override { return kParameters; }
  std::vector<std::string> parameterNames() const override { return {"k_d", "k_l"}; }
  /// Every parameter is a positive physical constant.
  ParameterDomain parameterDomain(int) const override {
    return {0.0, std::numeric_limits<double>::infinity()};
  }
  std::vector<std::string> stateNames() const override;
  std::vector<std::string> controlNames() const override { return {"u1", "u2", "u3", "u4"}; }
  std::vector<std::string> stateUnits() const override;
  std::vector<std::string> controlUnits() const override { return {"N", "N", "N", "N"}; }
  std::vector<std::string> parameterUnits() const override { return {"N m s^2", "N s^2"}; }
  double dt() const { return dt_; }
  /// Rotor force of each rotor at hover with the nominal lift: m g / 4.
  static double hoverForce() { return kMass * kGravity / 4.0; }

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
