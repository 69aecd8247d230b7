// uq_quadrature: writes the Gauss rule of a polynomial family's probability density to HDF5.
//
//   uq_quadrature --family hermite|legendre|laguerre|jacobi --order N [--alpha A] [--beta B]
//                 --out FILE.h5 [--overwrite]
//
// Output: /nodes, /weights (float64, length N, nodes ascending, weights summing to 1) and root
// attributes family, order, alpha, beta. Bad arguments: one-line error, exit status 2, no file.

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "gpcddp/apps/build_info.hpp"
#include "gpcddp/apps/usage_error.hpp"
#include "gpcddp/io/h5_writer.hpp"
#include "gpcddp/uq/gauss_quadrature.hpp"

namespace {

using gpcddp::apps::UsageError;
using gpcddp::uq::PolynomialFamily;

constexpr double kMaxShape = 1e6;  // alpha, beta upper bound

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
  app.add_option("--order", order, "number of nodes N >= 1")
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
  if (order < 1)
    throw UsageError("--order " + std::to_string(order) + " is out of range: must be >= 1");
  if (order > 2000)
    throw UsageError("--order " + std::to_string(order) + " is out of range: must be <= 2000");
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
  const gpcddp::uq::QuadratureRule rule = gpcddp::uq::gaussQuadrature(f, order);
  // Large Hermite (n >= 728) and Laguerre (n >= 364) rules underflow their weights in double
  // with today's Golub-Welsch normalization: refused, never written.
  if (!rule.nodes.allFinite() || !rule.weights.allFinite())
    throw std::runtime_error("the " + std::to_string(order) + "-point " + f.name() +
                             " rule is not finite in double precision (its weights underflow); "
                             "nothing written");

  gpcddp::io::H5Writer writer(out);
  writer.writeVector("/nodes", rule.nodes);
  writer.writeVector("/weights", rule.weights);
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
