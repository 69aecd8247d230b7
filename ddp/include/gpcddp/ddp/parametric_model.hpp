#pragma once
// A discrete-time model with explicit physical parameters: x_{k+1} = f(x_k, u_k; zeta).
// The same code gives the nominal model (mean parameters), every Monte Carlo realization, and
// the integrand of the gPC Galerkin projection.

#include <limits>
#include <string>
#include <vector>

#include "gpcddp/ddp/dynamics_model.hpp"

namespace gpcddp::ddp {

/// The open interval (lower, upper) of a parameter's physically valid values (e.g. a wheel
/// radius > 0). Distributions whose quadrature nodes or bulk leave it are refused by the
/// scenario reader; a sampled realization outside it is redrawn (montecarlo::sampleParameters).
struct ParameterDomain {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool contains(double v) const { return v > lower && v < upper; }
};

class ParametricModel {
 public:
  virtual ~ParametricModel() = default;

  virtual int stateSize() const = 0;
  virtual int controlSize() const = 0;
  virtual int parameterSize() const = 0;
  /// Names of the parameters, in the order of zeta.
  virtual std::vector<std::string> parameterNames() const = 0;
  /// Names of the states, in the order of x.
  virtual std::vector<std::string> stateNames() const = 0;
  /// Names of the controls, in the order of u (default u0, u1, ...).
  virtual std::vector<std::string> controlNames() const;
  /// Units of the states, controls and parameters, as written into output files (e.g. "m",
  /// "rad/s", "N s^2"; default "" each: not declared).
  virtual std::vector<std::string> stateUnits() const;
  virtual std::vector<std::string> controlUnits() const;
  virtual std::vector<std::string> parameterUnits() const;
  /// The valid values of parameter i (default: all reals).
  virtual ParameterDomain parameterDomain(int /*i*/) const { return {}; }
  /// The largest speed [position units / s] the position can move at with controls in
  /// [lower, upper] and parameters zeta, used to refuse goals that no plan can reach within the
  /// horizon; infinity (the default) where the model bounds none or does not say.
  virtual double maxSpeed(const ConstVectorRef& /*zeta*/, const ConstVectorRef& /*lower*/,
                          const ConstVectorRef& /*upper*/) const {
    return std::numeric_limits<double>::infinity();
  }

  /// xNext = f(x, u; zeta). Must not allocate.
  virtual void calc(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta,
                    VectorRef xNext) const = 0;
  /// df/dx (n x n), df/du (n x m) and df/dzeta (n x p) at (x, u; zeta); every entry of each is
  /// written. df/dzeta is optional: a caller that does not need it (every solver) passes an
  /// empty fzeta (0 x 0), which must then be left alone. Must not allocate. The default throws
  /// std::logic_error: a model with calc() only runs inside NumDiffModel (numdiff_model.hpp).
  virtual void calcDiff(const ConstVectorRef& x, const ConstVectorRef& u,
                        const ConstVectorRef& zeta, MatrixRef fx, MatrixRef fu,
                        MatrixRef fzeta) const;
  /// calc() and the state and control Jacobians of calcDiff() at the same point in one
  /// call, with the same results (no df/dzeta: no solver needs it). Models override it to
  /// compute their shared terms (e.g. trigonometric functions) once. calcDiff of
  /// FixedParameterDynamics and of the gPC dynamics (at every quadrature node) call it. Must not
  /// allocate (the default calls calc() and calcDiff() with an empty fzeta).
  virtual void calcWithDiff(const ConstVectorRef& x, const ConstVectorRef& u,
                            const ConstVectorRef& zeta, VectorRef xNext, MatrixRef fx,
                            MatrixRef fu) const;

  /// Whether calcHessianProduct() is implemented (then the nominal and the gPC dynamics built
  /// on this model offer the solver their second-order terms).
  virtual bool hasHessianProduct() const { return false; }
  /// Hxx = sum_i w_i d2f_i/dx2 (n x n), Hux = sum_i w_i d2f_i/du dx (m x n) and
  /// Huu = sum_i w_i d2f_i/du2 (m x m) at (x, u; zeta), for a weight vector w (n); every entry
  /// is written. Must not allocate. The default throws std::logic_error.
  virtual void calcHessianProduct(const ConstVectorRef& x, const ConstVectorRef& u,
                                  const ConstVectorRef& zeta, const ConstVectorRef& w,
                                  MatrixRef Hxx, MatrixRef Hux, MatrixRef Huu) const;
};

/// The parametric model with the parameters fixed (e.g. at their means) as a DynamicsModel.
class FixedParameterDynamics final : public DynamicsModel {
 public:
  FixedParameterDynamics(std::shared_ptr<const ParametricModel> model, VectorXd parameters);

  int stateSize() const override { return model_->stateSize(); }
  int controlSize() const override { return model_->controlSize(); }
  std::unique_ptr<DynamicsData> createData() const override;
  void calc(DynamicsData& data, const ConstVectorRef& x, const ConstVectorRef& u) const override;
  void calcDiff(DynamicsData& data, const ConstVectorRef& x,
                const ConstVectorRef& u) const override;
  bool hasHessianProduct() const override { return model_->hasHessianProduct(); }
  void calcHessianProduct(DynamicsData& data, const ConstVectorRef& x, const ConstVectorRef& u,
                          const ConstVectorRef& w, MatrixRef Hxx, MatrixRef Hux,
                          MatrixRef Huu) const override;

  const VectorXd& parameters() const { return parameters_; }

 private:
  std::shared_ptr<const ParametricModel> model_;
  VectorXd parameters_;
};

}  // namespace gpcddp::ddp
