// uq::PolynomialChaos against closed forms: a polynomial model is reproduced exactly (its mean,
// variance and covariance from the inputs' moments), the Ishigami function's mean, variance and
// Sobol' indices (Ishigami & Homma 1990; Sudret 2008), and the germ maps.
#include <gtest/gtest.h>

#include <boost/math/constants/constants.hpp>
#include <cmath>

#include "gpcddp/uq/polynomial_chaos.hpp"
#include "gpcddp/uq/sparse_quadrature.hpp"

namespace {

using gpcddp::uq::PolynomialChaos;
using gpcddp::uq::RandomVariable;
using Eigen::MatrixXd;

// y1 = 1 + 2 a + 3 a b^2, y2 = a - b with a ~ N(1, 0.5), b ~ U(-1, 2).
MatrixXd polynomialModel(const MatrixXd& x) {
  MatrixXd y(x.rows(), 2);
  y.col(0) = 1.0 + 2.0 * x.col(0).array() + 3.0 * x.col(0).array() * x.col(1).array().square();
  y.col(1) = x.col(0) - x.col(1);
  return y;
}

TEST(PolynomialChaos, ReproducesAPolynomialModelAndItsMoments) {
  const std::vector<RandomVariable> inputs = {RandomVariable::normal(1.0, 0.5),
                                              RandomVariable::uniform(-1.0, 2.0)};
  int calls = 0;
  const auto pce = PolynomialChaos::project(
      [&](const MatrixXd& x) {
        ++calls;
        return polynomialModel(x);
      },
      inputs, 3);
  EXPECT_EQ(calls, 1) << "the model is called once, on every node";
  EXPECT_EQ(pce.outputs(), 2);
  // Moments of a ~ N(1, 1/4): E a = 1, E a^2 = 5/4; of b ~ U(-1, 2): E b = 1/2, E b^2 = 1,
  // E b^4 = (2^5 + 1) / 15 = 11/5, Var b = 3/4.
  const double eb2 = 1.0, eb4 = 11.0 / 5.0, ea2 = 1.25;
  const double mean1 = 1.0 + 2.0 + 3.0 * eb2;
  const double second1 = 1.0 + 4.0 * ea2 + 9.0 * ea2 * eb4 + 4.0 * 1.0 + 6.0 * eb2 +
                         12.0 * ea2 * eb2;  // E[(1 + 2a + 3ab^2)^2]
  EXPECT_NEAR(pce.mean()[0], mean1, 1e-12);
  EXPECT_NEAR(pce.variance()[0], second1 - mean1 * mean1, 1e-11);
  EXPECT_NEAR(pce.mean()[1], 0.5, 1e-13);
  EXPECT_NEAR(pce.variance()[1], 0.25 + 0.75, 1e-13);
  // Cov(y1, y2) = E[y1 (a - b)] - E y1 E y2.
  const double eb3 = (16.0 - 1.0) / 12.0;  // E b^3 = (2^4 - (-1)^4) / (4 * 3)
  const double ey1y2 = (1.0 + 2.0 * ea2 + 3.0 * ea2 * eb2) - (0.5 + 2.0 * 0.5 + 3.0 * eb3);
  EXPECT_NEAR(pce.covariance()(0, 1), ey1y2 - mean1 * 0.5, 1e-11);
  EXPECT_NEAR(pce.covariance()(1, 0), pce.covariance()(0, 1), 1e-14);
  // The surrogate is the model at new points, in physical units.
  MatrixXd x(4, 2);
  x << 0.3, -0.9, 2.5, 1.7, -1.0, 0.0, 1.0, 3.0;  // the last one outside b's support
  EXPECT_LT((pce.evaluate(x) - polynomialModel(x)).cwiseAbs().maxCoeff(), 1e-11);
  // y2 is additive: its first and total indices agree, a's share Var a / Var y2 = 1/4.
  EXPECT_NEAR(pce.sobolFirst()(1, 0), 0.25, 1e-13);
  EXPECT_NEAR(pce.sobolTotal()(1, 0), 0.25, 1e-13);
  EXPECT_NEAR(pce.sobolFirst()(1, 1), 0.75, 1e-13);
  // Germ maps: a = 1 + 0.5 xi, b = 0.5 + 1.5 xi.
  const MatrixXd germs = pce.toGerm(x);
  EXPECT_NEAR(germs(1, 0), 3.0, 1e-15);
  EXPECT_NEAR(germs(1, 1), 0.8, 1e-15);
  EXPECT_LT((pce.toPhysical(germs) - x).cwiseAbs().maxCoeff(), 1e-15);
}

// Ishigami: y = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_k ~ U(-pi, pi), a = 7, b = 0.1.
TEST(PolynomialChaos, IshigamiMomentsAndSobolIndicesMatchTheClosedForms) {
  const double pi = boost::math::constants::pi<double>(), a = 7.0, b = 0.1;
  const std::vector<RandomVariable> inputs(3, RandomVariable::uniform(-pi, pi));
  const auto ishigami = [&](const MatrixXd& x) {
    MatrixXd y(x.rows(), 1);
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      y(i, 0) = std::sin(x(i, 0)) + a * std::pow(std::sin(x(i, 1)), 2) +
                b * std::pow(x(i, 2), 4) * std::sin(x(i, 0));
    return y;
  };
  const double pi4 = std::pow(pi, 4), pi8 = std::pow(pi, 8);
  const double v1 = 0.5 * std::pow(1.0 + b * pi4 / 5.0, 2), v2 = a * a / 8.0;
  const double v13 = b * b * pi8 * (1.0 / 18.0 - 1.0 / 50.0);
  const double variance = v1 + v2 + v13;
  for (bool sparse : {false, true}) {
    SCOPED_TRACE(sparse ? "sparse" : "tensor");
    const int order = 10;
    const auto pce =
        sparse ? PolynomialChaos::project(
                     ishigami, inputs, order,
                     gpcddp::uq::SparseQuadrature(gpcddp::uq::germFamilies(inputs), order + 1))
               : PolynomialChaos::project(ishigami, inputs, order);
    EXPECT_NEAR(pce.mean()[0], a / 2.0, 1e-6);
    EXPECT_NEAR(pce.variance()[0], variance, 1e-3 * variance);
    EXPECT_NEAR(pce.sobolFirst()(0, 0), v1 / variance, 2e-3);
    EXPECT_NEAR(pce.sobolFirst()(0, 1), v2 / variance, 2e-3);
    EXPECT_NEAR(pce.sobolFirst()(0, 2), 0.0, 1e-6);
    EXPECT_NEAR(pce.sobolTotal()(0, 0), (v1 + v13) / variance, 2e-3);
    EXPECT_NEAR(pce.sobolTotal()(0, 2), v13 / variance, 2e-3);
  }
}

TEST(PolynomialChaos, RefusesBadModelsAndArguments) {
  const std::vector<RandomVariable> inputs = {RandomVariable::normal(0.0, 1.0)};
  const auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] {
              PolynomialChaos::project([](const MatrixXd& x) { return MatrixXd(x.rows() + 1, 1); },
                                       inputs, 2);
            }).find("one row per point"),
            std::string::npos);
  EXPECT_NE(message([&] {
              PolynomialChaos::project(
                  [](const MatrixXd& x) {
                    MatrixXd y = x;
                    y(1, 0) = std::nan("");
                    return y;
                  },
                  inputs, 2);
            }).find("non-finite value at node 1"),
            std::string::npos);
  EXPECT_NE(message([&] {
              PolynomialChaos::project([](const MatrixXd& x) { return x; }, inputs, -1);
            }).find("order must be >= 0"),
            std::string::npos);
  EXPECT_NE(message([&] { PolynomialChaos::project([](const MatrixXd& x) { return x; }, {}, 2); })
                .find("inputs must not be empty"),
            std::string::npos);
  const auto pce = PolynomialChaos::project([](const MatrixXd& x) { return x; }, inputs, 1);
  EXPECT_NE(message([&] { pce.evaluate(MatrixXd::Zero(3, 2)); }).find("must have 1 columns"),
            std::string::npos);
  // A deterministic input (std 0): every value maps to germ 0, the chaos is the constant.
  const auto fixed = PolynomialChaos::project([](const MatrixXd& x) { return x; },
                                              {RandomVariable::normal(2.0, 0.0)}, 2);
  EXPECT_EQ(fixed.mean()[0], 2.0);
  EXPECT_EQ(fixed.variance()[0], 0.0);
  EXPECT_EQ(fixed.toGerm(MatrixXd::Constant(1, 1, 5.0))(0, 0), 0.0);
}

}  // namespace

namespace {
TEST(PolynomialChaos, RefusesTablesBeyondMemoryAndOverflowingOrders) {
  const auto f = [](const Eigen::MatrixXd& x) { Eigen::MatrixXd y = x.col(0); return y; };
  // Six normal inputs at order 8 on the tensor rule: 9^6 nodes x 3003 terms (1.6e9 entries).
  try {
    PolynomialChaos::project(f, std::vector(6, RandomVariable::normal(0.0, 1.0)), 8);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("use a sparse rule"), std::string::npos) << e.what();
  }
  // Hermite norms n! overflow double beyond n = 170.
  try {
    PolynomialChaos::project(f, {RandomVariable::normal(0.0, 1.0)}, 180,
                             gpcddp::uq::SparseQuadrature({gpcddp::uq::PolynomialFamily::hermite()},
                                                          3));
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("norm overflows"), std::string::npos) << e.what();
  }
}
}  // namespace
