// gPC-expanded dynamics: Jacobians against finite differences, closed-form moment propagation
// (exact where the expansion is exact), thread-count independence.
#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include "../support/scalar_model.hpp"

#include <boost/math/special_functions/binomial.hpp>
#include <random>

#include "../support/reference_problems.hpp"
#include "finite_difference.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/linear_dynamics.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"

using namespace gpcddp::ddp;
using gpcddp::testing::centralDifference;
using gpcddp::uq::RandomVariable;

namespace {

using gpcddp::testing::paperRobotGpcSystem;

// x_{k+1} = x_k + dt * (-b x_k): one state, no control effect, parameter b.
class Decay final : public ParametricModel {
 public:
  explicit Decay(double dt) : dt_(dt) {}
  int stateSize() const override { return 1; }
  int controlSize() const override { return 1; }
  int parameterSize() const override { return 1; }
  std::vector<std::string> parameterNames() const override { return {"beta"}; }
  std::vector<std::string> stateNames() const override { return {"u"}; }
  void calc(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& z,
            VectorRef next) const override {
    next[0] = x[0] * (1.0 - z[0] * dt_);
  }
  void calcDiff(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& z,
                MatrixRef fx, MatrixRef fu, MatrixRef fz) const override {
    fx(0, 0) = 1.0 - z[0] * dt_;
    fu(0, 0) = 0.0;
    if (fz.size() > 0) fz(0, 0) = -x[0] * dt_;
  }

 private:
  double dt_;
};

void expectJacobiansMatch(const GpcDynamics& f, const VectorXd& X, const VectorXd& u, double tol) {
  auto data = f.createData();
  f.calcDiff(*data, X, u);
  const int n = f.stateSize();
  auto other = f.createData();
  const MatrixXd fdX = centralDifference(
      [&](const VectorXd& xx, VectorXd& out) {
        f.calc(*other, xx, u);
        out = other->xNext;
      },
      X, n, 1e-6);
  const MatrixXd fdU = centralDifference(
      [&](const VectorXd& uu, VectorXd& out) {
        f.calc(*other, X, uu);
        out = other->xNext;
      },
      u, n, 1e-6);
  EXPECT_LT((data->fx - fdX).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((data->fu - fdU).cwiseAbs().maxCoeff(), tol);
  f.calc(*other, X, u);
  EXPECT_LE((other->xNext - data->xNext).cwiseAbs().maxCoeff(),
            1e-14 * (1.0 + data->xNext.cwiseAbs().maxCoeff()))
      << "calc and calcDiff must agree on F";
}

// dX'/dX straight from the Galerkin formula: sum_q P_qj df_i/dx_g(xi_q) Phi_qh, node by node.
MatrixXd galerkinStateJacobian(const GpcSystem& s, const VectorXd& X, const VectorXd& u) {
  const int n = s.stateSize(), K1 = s.terms(), Q = s.quadrature().size();
  const MatrixXd& phi = s.projector().phiAtNodes();
  const MatrixXd& proj = s.projector().projector();
  MatrixXd J = MatrixXd::Zero(n * K1, n * K1), fx(n, n), fu(n, s.controlSize()),
           fz(n, s.model().parameterSize());
  for (int q = 0; q < Q; ++q) {
    const VectorXd x = s.coefficients(X) * phi.row(q).transpose();
    s.model().calcDiff(x, u, s.parametersAtNodes().col(q), fx, fu, fz);
    for (int i = 0; i < n; ++i)
      for (int g = 0; g < n; ++g)
        for (int j = 0; j < K1; ++j)
          for (int h = 0; h < K1; ++h)
            J(i * K1 + j, g * K1 + h) += proj(q, j) * fx(i, g) * phi(q, h);
  }
  return J;
}

// fx of calcDiff equals the node-by-node Galerkin sum, and its recorded block structure is exact:
// zero blocks are zero, c I blocks are c I, and the counts are those of the model's Jacobian.
void expectBlocksMatchGalerkinSum(const std::shared_ptr<GpcSystem>& system, const VectorXd& X,
                                  const VectorXd& u, int expectedZero, int expectedScaledIdentity) {
  const GpcSystem& s = *system;
  const GpcDynamics f(system);
  auto data = f.createData();
  f.calcDiff(*data, X, u);
  const MatrixXd reference = galerkinStateJacobian(s, X, u);
  EXPECT_LT((data->fx - reference).cwiseAbs().maxCoeff(), 1e-14 * (1.0 + reference.norm()));
  const JacobianBlocks& blocks = data->fxBlocks;
  ASSERT_TRUE(blocks.known());
  ASSERT_EQ(blocks.blockSize(), s.terms());
  const int b = s.terms();
  int zero = 0, scaled = 0;
  for (int i = 0; i < blocks.blocks(); ++i)
    for (int g = 0; g < blocks.blocks(); ++g) {
      const MatrixXd block = data->fx.block(i * b, g * b, b, b);
      if (blocks.kind(i, g) == JacobianBlocks::Kind::Zero) {
        ++zero;
        EXPECT_TRUE(block.isZero(0.0)) << "block " << i << "," << g;
      } else if (blocks.kind(i, g) == JacobianBlocks::Kind::ScaledIdentity) {
        ++scaled;
        EXPECT_EQ(block, blocks.scale(i, g) * MatrixXd::Identity(b, b))
            << "block " << i << "," << g;
      }
    }
  EXPECT_EQ(zero, expectedZero);
  EXPECT_EQ(scaled, expectedScaledIdentity);
}

}  // namespace

TEST(GpcDynamics, JacobianBlocksMatchTheGalerkinSumNodeByNode) {
  // Robot: x and y depend on theta only through cos/sin (2 dense blocks), identities on the
  // diagonal, the other 4 blocks zero.
  const auto robot = paperRobotGpcSystem(2, 3);
  VectorXd X = robot->deterministicCoefficients(Eigen::Vector3d(0.4, -0.2, 0.7));
  for (int i = 0; i < X.size(); ++i)
    if (i % robot->terms() != 0) X[i] = 0.01 * (i % 7 - 3);
  expectBlocksMatchGalerkinSum(robot, X, Eigen::Vector2d(30.0, -12.0), 4, 3);
  // At zero control the robot does not move: df/dtheta = 0, and fx is the identity.
  expectBlocksMatchGalerkinSum(robot, X, Eigen::Vector2d::Zero(), 6, 3);
  // Quadrotor of the paper (2 uniform parameters, 3 x 3 nodes), hovering with a small attitude.
  const auto quadrotor = gpcddp::testing::paperQuadrotorGpcSystem();
  VectorXd x = VectorXd::Zero(12);
  x << 3.0, -3.0, 3.0, 0.05, -0.04, 0.1, 0.2, -0.1, 0.05, 0.3, -0.2, 0.1;
  VectorXd Xq = quadrotor->deterministicCoefficients(x);
  for (int i = 0; i < Xq.size(); ++i)
    if (i % quadrotor->terms() != 0) Xq[i] = 1e-3 * (i % 5 - 2);
  // Constant: 11 diagonal entries (all but roll/roll), position/velocity (3), roll/p (1). Varying
  // (23): attitude kinematics (11), thrust direction (8: d zdot / d psi is 0), gyroscopic coupling
  // (4: zero about z since I_xx = I_yy).
  expectBlocksMatchGalerkinSum(quadrotor, Xq, Eigen::Vector4d(1.1, 1.2, 1.0, 1.15), 144 - 15 - 23,
                               15);
}

// The gPC Hessian product against central differences of (F_X^T w, F_u^T w).
void expectHessianProductMatches(const GpcDynamics& f, const VectorXd& X, const VectorXd& u,
                                 const VectorXd& w, double tol) {
  const int n = f.stateSize(), m = f.controlSize();
  ASSERT_TRUE(f.hasHessianProduct());
  auto data = f.createData();
  MatrixXd hxx(n, n), hux(m, n), huu(m, m);
  f.calcHessianProduct(*data, X, u, w, hxx, hux, huu);
  VectorXd xu(n + m);
  xu << X, u;
  auto other = f.createData();
  const MatrixXd fd = centralDifference(
      [&](const VectorXd& z, VectorXd& out) {
        f.calcDiff(*other, z.head(n), z.tail(m));
        out.resize(n + m);
        out << other->fx.transpose() * w, other->fu.transpose() * w;
      },
      xu, n + m, 1e-6);
  const double scale = 1.0 + fd.cwiseAbs().maxCoeff();
  EXPECT_LT((hxx - fd.topLeftCorner(n, n)).cwiseAbs().maxCoeff(), tol * scale);
  EXPECT_LT((hux - fd.bottomLeftCorner(m, n)).cwiseAbs().maxCoeff(), tol * scale);
  EXPECT_LT((huu - fd.bottomRightCorner(m, m)).cwiseAbs().maxCoeff(), tol * scale);
  EXPECT_LT((hxx - hxx.transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale);
}

TEST(GpcDynamics, HessianProductMatchesFiniteDifferences) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-1, 1);
  const auto robot = paperRobotGpcSystem(2, 3);
  const GpcDynamics fr(robot);
  for (int trial = 0; trial < 3; ++trial) {
    VectorXd X = robot->deterministicCoefficients(Eigen::Vector3d(U(rng), U(rng), 2 * U(rng)));
    VectorXd w(X.size());
    for (int i = 0; i < X.size(); ++i) {
      w[i] = U(rng);
      if (i % robot->terms() != 0) X[i] = 0.05 * U(rng);
    }
    expectHessianProductMatches(fr, X, Eigen::Vector2d(40 * U(rng), 40 * U(rng)), w, 1e-7);
  }
  const auto quadrotor = gpcddp::testing::paperQuadrotorGpcSystem();
  const GpcDynamics fq(quadrotor);
  VectorXd x(12);
  for (int i = 0; i < 12; ++i) x[i] = 0.5 * U(rng);
  VectorXd Xq = quadrotor->deterministicCoefficients(x), wq(Xq.size());
  for (int i = 0; i < Xq.size(); ++i) {
    wq[i] = U(rng);
    if (i % quadrotor->terms() != 0) Xq[i] = 0.02 * U(rng);
  }
  expectHessianProductMatches(fq, Xq, Eigen::Vector4d(1.1, 1.3, 0.9, 1.2), wq, 1e-7);
}

TEST(GpcDynamics, UnderResolvedQuadratureKeepsConstantBlocksDense) {
  // With 2 points per dimension the discrete Gram matrix of a degree-2 basis is not the identity,
  // so a constant df_i/dx_g gives c G, not c I: no block may be declared c I.
  const auto robot = paperRobotGpcSystem(2, 2);
  VectorXd X = robot->deterministicCoefficients(Eigen::Vector3d(0.4, -0.2, 0.7));
  expectBlocksMatchGalerkinSum(robot, X, Eigen::Vector2d(30.0, -12.0), 4, 0);
}

TEST(GpcDynamics, RobotJacobiansMatchFiniteDifferences) {
  const auto system = paperRobotGpcSystem(2, 4);
  const GpcDynamics f(system);
  std::mt19937 rng(5);
  std::normal_distribution<double> N01;
  for (int trial = 0; trial < 5; ++trial) {
    VectorXd X = system->deterministicCoefficients(Eigen::Vector3d(N01(rng), N01(rng), N01(rng)));
    for (int i = 0; i < X.size(); ++i)
      if (i % system->terms() != 0) X[i] = 0.05 * N01(rng);
    const Eigen::Vector2d u(40 * N01(rng), 40 * N01(rng));
    expectJacobiansMatch(f, X, u, 1e-7);
  }
}

TEST(GpcDynamics, QuadrotorJacobiansMatchFiniteDifferences) {
  const double kd = Quadrotor::kMeanDrag, kl = Quadrotor::kMeanLift;
  std::vector<RandomVariable> params = {RandomVariable::uniformAround(kd, kd / 3),
                                        RandomVariable::uniformAround(kl, kl / 3)};
  const auto system =
      std::make_shared<GpcSystem>(std::make_shared<Quadrotor>(0.02), params,
                                  std::vector<UncertainInitialState>{}, GpcSettings{2, {5, 5}});
  ASSERT_EQ(system->expandedSize(), 72);
  const GpcDynamics f(system);
  std::mt19937 rng(9);
  std::normal_distribution<double> N01;
  VectorXd x(12);
  for (int i = 0; i < 12; ++i) x[i] = 0.3 * N01(rng);
  VectorXd X = system->deterministicCoefficients(x);
  for (int i = 0; i < X.size(); ++i)
    if (i % system->terms() != 0) X[i] = 0.02 * N01(rng);
  expectJacobiansMatch(f, X, Eigen::Vector4d(1.0, 1.3, 0.9, 1.2), 1e-7);
}

TEST(GpcDynamics, DecayWithMixedHermiteLegendreMatchesClosedForm) {
  // u' = -beta u, u(0) = alpha, alpha ~ N(1.5, 0.2), beta ~ U(0.1, 0.2); Euler steps of dt:
  // u_k = alpha (1 - beta dt)^k, so E[u_k] = E[alpha] E[c^k] and E[u_k^2] = E[alpha^2] E[c^2k]
  // with c = 1 - beta dt, E[c^j] = ((1 - 0.1 dt)^{j+1} - (1 - 0.2 dt)^{j+1}) / (0.1 dt (j+1)).
  const double dt = 0.5;
  auto ec = [dt](int j) {
    return (std::pow(1 - 0.1 * dt, j + 1) - std::pow(1 - 0.2 * dt, j + 1)) / (0.1 * dt * (j + 1));
  };
  const RandomVariable alpha = RandomVariable::normal(1.5, 0.2);
  const RandomVariable beta = RandomVariable::uniform(0.1, 0.2);
  const int steps = 40;
  double previousError = std::numeric_limits<double>::infinity();
  for (int r : {1, 2, 3, 4}) {
    const auto system = std::make_shared<GpcSystem>(
        std::make_shared<Decay>(dt), std::vector<RandomVariable>{beta},
        std::vector<UncertainInitialState>{{0, alpha}}, GpcSettings{r, {r + 2, r + 2}});
    EXPECT_EQ(system->basis().families()[0].kind(), gpcddp::uq::FamilyKind::Legendre);
    EXPECT_EQ(system->basis().families()[1].kind(), gpcddp::uq::FamilyKind::Hermite);
    const GpcDynamics f(system);
    auto data = f.createData();
    VectorXd X = system->initialCoefficients(VectorXd::Constant(1, 0.0));
    EXPECT_NEAR(system->mean(X)[0], 1.5, 1e-15);
    EXPECT_NEAR(system->covariance(X)(0, 0), 0.04, 1e-15);
    double worst = 0.0;
    for (int k = 1; k <= steps; ++k) {
      f.calc(*data, X, VectorXd::Zero(1));
      X = data->xNext;
      const double mean = 1.5 * ec(k);
      const double variance = (1.5 * 1.5 + 0.04) * ec(2 * k) - mean * mean;
      const double errMean = std::abs(system->mean(X)[0] - mean);
      const double errVar = std::abs(system->covariance(X)(0, 0) - variance);
      if (k + 1 <= r) {  // u_k has total degree k + 1 <= r: the expansion is exact
        EXPECT_LT(errMean, 1e-12) << "r=" << r << " k=" << k;
        EXPECT_LT(errVar, 1e-12) << "r=" << r << " k=" << k;
      }
      worst = std::max(worst, errVar / variance);
    }
    EXPECT_LT(worst, previousError) << "truncation error must fall with r";
    previousError = worst;
  }
  EXPECT_LT(previousError, 1e-4);  // r = 4 over 40 steps
}

TEST(GpcDynamics, LinearSystemWithGaussianParameterMatchesClosedForm) {
  // x+ = (1 + a dt) x, a ~ N(-0.5, 0.3): x_k = x0 c^k, c = 1 + a dt ~ N(m, s^2),
  // E[c^j] = sum_{i even} binom(j, i) m^{j-i} s^i (i-1)!!.
  class Scale final : public gpcddp::testing::ScalarModel {
   public:
    Scale() : ScalarModel("a", "x") {}
    void calc(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& z,
              VectorRef n) const override {
      n[0] = (1 + 0.1 * z[0]) * x[0] + 0.1 * u[0];
    }
    void calcDiff(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& z,
                  MatrixRef fx, MatrixRef fu, MatrixRef fz) const override {
      fx(0, 0) = 1 + 0.1 * z[0];
      fu(0, 0) = 0.1;
      if (fz.size() > 0) fz(0, 0) = 0.1 * x[0];
    }
  };
  const double m = 1 - 0.05, s = 0.03;
  auto moment = [&](int j) {
    double sum = 0, dfact = 1;
    for (int i = 0; i <= j; i += 2) {
      if (i >= 2) dfact *= (i - 1);
      sum += boost::math::binomial_coefficient<double>(j, i) * std::pow(m, j - i) * std::pow(s, i) *
             dfact;
    }
    return sum;
  };
  const int r = 6;
  const auto system = std::make_shared<GpcSystem>(
      std::make_shared<Scale>(), std::vector<RandomVariable>{RandomVariable::normal(-0.5, 0.3)},
      std::vector<UncertainInitialState>{}, GpcSettings{r, {r + 2}});
  const GpcDynamics f(system);
  auto data = f.createData();
  VectorXd X = system->initialCoefficients(VectorXd::Constant(1, 2.0));
  for (int k = 1; k <= 30; ++k) {
    f.calc(*data, X, VectorXd::Zero(1));
    X = data->xNext;
    const double mean = 2 * moment(k), var = 4 * moment(2 * k) - mean * mean;
    if (k <= r) {
      EXPECT_NEAR(system->mean(X)[0], mean, 1e-12) << k;
      EXPECT_NEAR(system->covariance(X)(0, 0), var, 1e-12) << k;
    } else {
      EXPECT_NEAR(system->mean(X)[0], mean, 1e-9 * mean) << k;
      EXPECT_NEAR(system->covariance(X)(0, 0), var, 1e-4 * var) << k;
    }
  }
}

TEST(GpcDynamics, ParallelNodesAreBitwiseIdenticalForAnyThreadCount) {
  const auto system = paperRobotGpcSystem(2, 8);
  const GpcDynamics serial(system, false), parallel(system, true);
  VectorXd X = system->deterministicCoefficients(Eigen::Vector3d(0.3, 0.1, 0.7));
  for (int i = 0; i < X.size(); ++i)
    if (i % system->terms() != 0) X[i] = 0.01 * (i % 7);
  const Eigen::Vector2d u(30, 25);
  auto ref = serial.createData();
  serial.calcDiff(*ref, X, u);
  for (int threads : {1, 2, 8}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    auto d = parallel.createData();
    parallel.calcDiff(*d, X, u);
    EXPECT_EQ(d->xNext, ref->xNext) << threads;
    EXPECT_EQ(d->fx, ref->fx) << threads;
    EXPECT_EQ(d->fu, ref->fu) << threads;
  }
}

TEST(GpcSystem, RejectsInconsistentSpecifications) {
  std::vector<RandomVariable> two(2, RandomVariable::normal(0.2, 0.01));
  EXPECT_THROW(GpcSystem(std::make_shared<WheeledRobot>(0.02), two, {}, GpcSettings{}),
               std::invalid_argument);
  std::vector<RandomVariable> three(3, RandomVariable::normal(0.2, 0.01));
  EXPECT_THROW(GpcSystem(std::make_shared<WheeledRobot>(0.02), three,
                         {{5, RandomVariable::normal(0, 1)}}, GpcSettings{}),
               std::invalid_argument);
  EXPECT_THROW(GpcSystem(std::make_shared<WheeledRobot>(0.02), three, {}, GpcSettings{2, {3, 3}}),
               std::invalid_argument);
}
