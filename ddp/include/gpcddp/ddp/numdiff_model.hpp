#pragma once
// Numerical differences for parametric models (after Crocoddyl's numdiff): a wrapper that gives
// any model central-difference Jacobians, and a checker that measures a model's analytic
// derivatives against them.
//
// Steps: h max(1, |v_j|) for state and control entries, h max(|zeta_j|, 1e-300) for parameters
// (the quadrotor's are of order 1e-7: a step relative to each keeps the difference meaningful).
// With the default h = 1e-6 the truncation error is O(h^2) and the rounding error O(eps / h),
// about 1e-10 relative for smooth models.

#include <memory>

#include "gpcddp/ddp/parametric_model.hpp"

namespace gpcddp::ddp {

/// A model's Jacobians by central differences of its calc(); everything else forwarded. No
/// Hessian products (a solver over it runs Gauss–Newton DDP). Does not allocate: its scratch
/// lives on the stack, which bounds the sizes (kMaxSize).
class NumDiffModel final : public ParametricModel {
 public:
  static constexpr int kMaxSize = 64;  ///< largest n, m or p

  /// Throws std::invalid_argument for a null model, h <= 0 or a size above kMaxSize.
  explicit NumDiffModel(std::shared_ptr<const ParametricModel> model, double step = 1e-6);

  int stateSize() const override { return model_->stateSize(); }
  int controlSize() const override { return model_->controlSize(); }
  int parameterSize() const override { return model_->parameterSize(); }
  std::vector<std::string> parameterNames() const override { return model_->parameterNames(); }
  std::vector<std::string> stateNames() const override { return model_->stateNames(); }
  std::vector<std::string> controlNames() const override { return model_->controlNames(); }
  std::vector<std::string> stateUnits() const override { return model_->stateUnits(); }
  std::vector<std::string> controlUnits() const override { return model_->controlUnits(); }
  std::vector<std::string> parameterUnits() const override { return model_->parameterUnits(); }
  ParameterDomain parameterDomain(int i) const override { return model_->parameterDomain(i); }

  void calc(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta,
            VectorRef xNext) const override;
  /// Central differences of calc(); fzeta optional (empty: not computed).
  void calcDiff(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& zeta,
                MatrixRef fx, MatrixRef fu, MatrixRef fzeta) const override;

  const ParametricModel& model() const { return *model_; }
  double stepSize() const { return step_; }

 private:
  std::shared_ptr<const ParametricModel> model_;
  double step_;
};

/// The largest deviations of a model's analytic derivatives from central differences, column by
/// column relative to max(1, the column's largest |entry|): fx, fu, fzeta of calcDiff(); the
/// combined call calcWithDiff() against calc() and calcDiff() (next state, fx, fu);
/// and, when the model has them, the Hessian products against central differences of
/// fx^T w and fu^T w. -1 where not checked; infinity where the model left an entry unwritten
/// (the checker fills every output with NaN before the call) or wrote a non-finite one.
struct DerivativeCheck {
  double fx = -1.0, fu = -1.0, fzeta = -1.0;
  double combined = -1.0;
  double hxx = -1.0, hux = -1.0, huu = -1.0;
  /// The largest of the checked deviations.
  double worst() const;
};

/// Checks `model` at (x, u; zeta) with weight w (n entries; used for the Hessian products).
/// Throws std::invalid_argument on mismatched sizes.
DerivativeCheck checkDerivatives(const ParametricModel& model, const VectorXd& x, const VectorXd& u,
                                 const VectorXd& zeta, const VectorXd& w, double step = 1e-6);

}  // namespace gpcddp::ddp
