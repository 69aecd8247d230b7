// uq_quadrature: writes the Gauss rule of a polynomial family's probability density to HDF5.
//
//   uq_quadrature --family hermite|legendre|laguerre|jacobi --order N [--alpha A] [--beta B]
//                 --out FILE.h5 [--overwrite]
//
// Output: /nodes, /weights (float64, length N, nodes ascending, weights summing to 1; a weight
// below the smallest normal double, 2.2e-308, in the far tails of large Hermite and Laguerre
// rules is stored as 0) and root attributes family, order, alpha, beta. N in [1, 10000].
// Bad arguments: one-line error, exit status 2, no file. A rule that cannot be computed: exit
// status 1, no file. The file is written under a temporary name and renamed when complete.

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "gpcddp/apps/build_info.hpp"
#include "gpcddp/apps/usage_error.hpp"
#include "gpcddp/io/h5_writer.hpp"
#include "gpcddp/uq/gauss_quadrature.hpp"

namespace {

using gpcddp::apps::UsageError;
using gpcddp::uq::PolynomialFamily;

constexpr double kMaxShape = 1e6;  // alpha, beta upper bound
// The rules cost O(N^2) (under 0.1 s at N = 10000); their accuracy is tested up to this N.
constexpr int kMaxOrder = 10000;

std::string formatValue(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

int run(int argc, char** argv) {
  CLI::App app{"Gauss quadrature rule of an orthogonal polynomial family's probability density"};
  std::string family;
  int order = 0;
  double alpha = 0.0, beta = 0.0;
  std::string out;
  app.add_option("--family", family, "hermite | legendre | laguerre | jacobi")->required();
  app.add_option("--order", order, "number of nodes N, 1 <= N <= 10000")
      ->required()
      ->check(gpcddp::apps::decimalIntegerCheck);
  auto* alphaOption = app.add_option("--alpha", alpha, "Laguerre alpha or Jacobi alpha (> -1)");
  auto* betaOption = app.add_option("--beta", beta, "Jacobi beta (> -1)");
  app.add_option("--out", out, "output HDF5 file")->required();
  bool overwrite = false;
  app.add_flag("--overwrite", overwrite, "replace an existing output file");
  if (!gpcddp::apps::parseCommandLine(app, argc, argv)) return 0;

  if (family != "hermite" && family != "legendre" && family != "laguerre" && family != "jacobi")
    throw UsageError("--family '" + family +
                     "' is unknown: allowed hermite, legendre, laguerre, jacobi");
  if (order < 1 || order > kMaxOrder)
    throw UsageError("--order " + std::to_string(order) + " is out of range: allowed [1, " +
                     std::to_string(kMaxOrder) + "]");
  const bool takesAlpha = family == "laguerre" || family == "jacobi";
  if (alphaOption->count() && !takesAlpha)
    throw UsageError("--alpha applies only to laguerre and jacobi, not " + family);
  if (betaOption->count() && family != "jacobi")
    throw UsageError("--beta applies only to jacobi, not " + family);
  // A documented bound on the shape parameters: near the double range the recurrence
  // overflows and the eigensolver fails, far beyond any density a model would use.
  if (!std::isfinite(alpha) || alpha <= -1.0 || alpha > kMaxShape)
    throw UsageError("--alpha " + formatValue(alpha) + " is out of range: allowed (-1, 1e6]");
  if (!std::isfinite(beta) || beta <= -1.0 || beta > kMaxShape)
    throw UsageError("--beta " + formatValue(beta) + " is out of range: allowed (-1, 1e6]");
  gpcddp::apps::requireWritableOutput("--out", out);
  if (!overwrite && gpcddp::apps::pathExists(out))
    throw UsageError("--out '" + out + "' exists: pass --overwrite to replace it");

  const PolynomialFamily f = family == "hermite"    ? PolynomialFamily::hermite()
                             : family == "legendre" ? PolynomialFamily::legendre()
                             : family == "laguerre" ? PolynomialFamily::laguerre(alpha)
                                                    : PolynomialFamily::jacobi(alpha, beta);
  // Computed before the output is created: a rule that cannot be computed in double precision
  // (gaussQuadrature throws, naming the family and N) leaves no file behind (exit status 1).
  const gpcddp::uq::QuadratureRule rule = gpcddp::uq::gaussQuadrature(f, order);
  // gaussQuadrature never returns a non-finite rule; a second look costs nothing next to the
  // O(N^2) rule and keeps a non-finite number out of the file whatever happens upstream.
  if (!rule.nodes.allFinite() || !rule.weights.allFinite())
    throw std::runtime_error("the " + std::to_string(order) + "-point " + f.name() +
                             " rule is not finite in double precision; nothing written");

  gpcddp::io::H5Writer writer(out);
  writer.writeVector("/nodes", rule.nodes);
  writer.setAttribute("/nodes", "units", "1 (the family's variable)");
  writer.writeVector("/weights", rule.weights);
  writer.setAttribute("/weights", "units", "1 (the weights of the family's probability measure)");
  gpcddp::apps::writeBuildAttributes(writer, "uq_quadrature");
  writer.setAttribute("/", "family", f.name());
  writer.setAttribute("/", "order", order);
  writer.setAttribute("/", "alpha", f.alpha());
  writer.setAttribute("/", "beta", f.beta());
  writer.commit(overwrite);
  std::cout << "wrote " << order << "-point " << f.name() << " rule to "
            << gpcddp::apps::printable(out) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return gpcddp::apps::runGuarded("uq_quadrature", [&] { return run(argc, argv); });
}
