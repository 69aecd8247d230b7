#include "gpcddp/montecarlo/sample_validation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "gpcddp/montecarlo/random_stream.hpp"

namespace gpcddp::montecarlo {
namespace {

class OpenLoopController final : public ControllerInstance {
 public:
  explicit OpenLoopController(const MatrixXd& controls) : controls_(controls) {}
  double control(int k, const VectorXd&, VectorXd& u) override {
    u = controls_.col(k);
    return 0.0;
  }

 private:
  const MatrixXd& controls_;
};

}  // namespace

std::unique_ptr<ControllerInstance> OpenLoopPolicy::start(int) const {
  return std::make_unique<OpenLoopController>(controls_);
}

VectorXd sampleParameters(const std::vector<uq::RandomVariable>& parameters, std::uint64_t seed,
                          int realization) {
  RandomStream stream(seed, static_cast<std::uint64_t>(realization), StreamPurpose::Realizations);
  VectorXd zeta(static_cast<Eigen::Index>(parameters.size()));
  for (std::size_t j = 0; j < parameters.size(); ++j)
    zeta[static_cast<Eigen::Index>(j)] = parameters[j].sample(stream);
  return zeta;
}

Realization simulateRealization(const SimulationSetup& setup, const Policy& policy, int realization,
                                const VectorXd& parameters) {
  const int n = setup.model->stateSize(), m = setup.model->controlSize(), N = setup.horizon;
  Realization r;
  r.parameters = parameters;
  r.states = MatrixXd::Zero(n, N + 1);
  r.controls = MatrixXd::Zero(m, N);
  r.solveTime = VectorXd::Zero(N);
  r.states.col(0) = setup.x0;
  auto controller = policy.start(realization);
  VectorXd x = setup.x0, u(m), next(n);
  for (int k = 0; k < N; ++k) {
    r.solveTime[k] = controller->control(k, x, u);
    r.controls.col(k) = u;
    setup.model->step(x, u, parameters, next);
    if (!next.allFinite() || !u.allFinite()) {
      r.status = RealizationStatus::NonFiniteState;
      // Keep the last finite state for the rest of the trajectory (no NaN in the output).
      for (int j = k + 1; j <= N; ++j) r.states.col(j) = x;
      if (!u.allFinite()) r.controls.col(k).setZero();
      break;
    }
    x = next;
    r.states.col(k + 1) = x;
  }
  r.controllerStatus = controller->status();
  if (r.status == RealizationStatus::Ok && r.controllerStatus != 0)
    r.status = RealizationStatus::SolverIssue;
  return r;
}

std::vector<Realization> simulate(const SimulationSetup& setup, const Policy& policy, int count,
                                  std::uint64_t seed, bool parallel,
                                  const std::function<void()>& onDone) {
  if (!setup.model) throw std::invalid_argument("simulate: null model");
  if (count < 0) throw std::invalid_argument("simulate: negative realization count");
  if (setup.x0.size() != setup.model->stateSize())
    throw std::invalid_argument("simulate: x0 has the wrong size");
  std::vector<Realization> out(static_cast<std::size_t>(count));
  auto run = [&](int i) {
    out[static_cast<std::size_t>(i)] =
        simulateRealization(setup, policy, i, sampleParameters(setup.parameters, seed, i));
    if (onDone) onDone();
  };
  if (parallel)
    tbb::parallel_for(tbb::blocked_range<int>(0, count, 1), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i != r.end(); ++i) run(i);
    });
  else
    for (int i = 0; i < count; ++i) run(i);
  return out;
}

ValidationStatistics validate(const std::vector<Realization>& realizations,
                              const ObstacleSet& obstacles, const Prediction* prediction) {
  ValidationStatistics st;
  st.realizations = static_cast<int>(realizations.size());
  if (realizations.empty()) return st;
  const int n = static_cast<int>(realizations[0].states.rows());
  const int knots = static_cast<int>(realizations[0].states.cols());
  const int R = st.realizations;
  st.mean.assign(knots, VectorXd::Zero(n));
  st.covariance.assign(knots, MatrixXd::Zero(n, n));
  st.collisions = MatrixXd::Zero(R, knots);
  st.trajectoryCollided = VectorXd::Zero(R);
  st.knotCollisionRate = VectorXd::Zero(knots);
  for (const auto& r : realizations)
    if (r.status != RealizationStatus::NonFiniteState) ++st.finiteRealizations;
  const int F = st.finiteRealizations;
  for (int i = 0; i < R; ++i) {
    const auto& r = realizations[static_cast<std::size_t>(i)];
    const bool finite = r.status != RealizationStatus::NonFiniteState;
    for (int k = 0; k < knots; ++k) {
      if (finite) {
        st.mean[k] += r.states.col(k) / F;
      }
      for (std::size_t o = 0; o < obstacles.centers.size(); ++o) {
        double d2 = 0.0;
        for (std::size_t a = 0; a < obstacles.positions.size(); ++a) {
          const double e = r.states(obstacles.positions[a], k) -
                           obstacles.centers[o][static_cast<Eigen::Index>(a)];
          d2 += e * e;
        }
        if (d2 < obstacles.radii[o] * obstacles.radii[o]) st.collisions(i, k) = 1.0;
      }
      if (st.collisions(i, k) > 0) st.trajectoryCollided[i] = 1.0;
    }
  }
  if (F > 1) {
    for (const auto& r : realizations) {
      if (r.status == RealizationStatus::NonFiniteState) continue;
      for (int k = 0; k < knots; ++k) {
        const VectorXd e = r.states.col(k) - st.mean[k];
        st.covariance[k] += e * e.transpose() / (F - 1);
      }
    }
  }
  long collided = 0;
  for (int i = 0; i < R; ++i) {
    if (realizations[static_cast<std::size_t>(i)].status == RealizationStatus::NonFiniteState)
      continue;
    collided += st.trajectoryCollided[i] > 0 ? 1 : 0;
    st.knotCollisionRate += st.collisions.row(i).transpose();  // counts, divided below
  }
  if (F > 0) st.knotCollisionRate /= F;
  st.collisionProbability = F > 0 ? clopperPearson(collided, F) : ProportionInterval{};

  if (prediction && F > 1) {
    st.meanError = VectorXd::Zero(knots);
    st.stdRelativeError = VectorXd::Zero(knots);
    for (int k = 0; k < knots; ++k) {
      for (int i = 0; i < n; ++i) {
        const double sdEmp = std::sqrt(std::max(0.0, st.covariance[k](i, i)));
        const double sdGpc = std::sqrt(std::max(0.0, prediction->covariance[k](i, i)));
        const double scale = std::max(sdEmp, 1e-12);
        st.meanError[k] =
            std::max(st.meanError[k], std::abs(prediction->mean[k][i] - st.mean[k][i]) / scale);
        if (sdEmp > 1e-12)
          st.stdRelativeError[k] = std::max(st.stdRelativeError[k], std::abs(sdGpc / sdEmp - 1.0));
      }
    }
    if (prediction->scaling.size() == knots && !obstacles.positions.empty()) {
      st.coverage = VectorXd::Zero(knots);
      const int dim = static_cast<int>(obstacles.positions.size());
      for (int k = 0; k < knots; ++k) {
        MatrixXd sigma(dim, dim);
        VectorXd zbar(dim);
        for (int a = 0; a < dim; ++a) {
          zbar[a] = prediction->mean[k][obstacles.positions[a]];
          for (int b = 0; b < dim; ++b)
            sigma(a, b) = prediction->covariance[k](obstacles.positions[a], obstacles.positions[b]);
        }
        Eigen::SelfAdjointEigenSolver<MatrixXd> eig(sigma);
        const double lmax = std::max(0.0, eig.eigenvalues()[dim - 1]);
        int inside = 0;
        for (const auto& r : realizations) {
          if (r.status == RealizationStatus::NonFiniteState) continue;
          VectorXd e(dim);
          for (int a = 0; a < dim; ++a) e[a] = r.states(obstacles.positions[a], k) - zbar[a];
          const VectorXd proj = eig.eigenvectors().transpose() * e;
          double d2 = 0.0;
          bool outside = false;
          for (int a = 0; a < dim; ++a) {
            const double l = eig.eigenvalues()[a];
            if (l > 1e-10 * lmax && lmax > 0)
              d2 += proj[a] * proj[a] / l;
            else if (std::abs(proj[a]) > 1e-9)
              outside = true;  // a deviation along a direction the model says has no spread
          }
          if (!outside && d2 <= prediction->scaling[k] * (1 + 1e-12)) ++inside;
        }
        st.coverage[k] = static_cast<double>(inside) / F;
      }
    }
  }
  return st;
}

}  // namespace gpcddp::montecarlo
