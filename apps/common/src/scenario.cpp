#include "gpcddp/apps/scenario.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/model_registry.hpp"
#include "gpcddp/mpc/guide_path.hpp"
#include "gpcddp/uq/gauss_quadrature.hpp"

namespace gpcddp::apps {
namespace {

// quadrature.sequence, in the order of uq::SparseSequence.
const std::vector<std::string> kSequenceNames = {"nested", "gauss", "clenshaw_curtis"};
constexpr double kMaxState = 1e6;  // largest |x0|, |x_goal|, obstacle centre, noise std

using nlohmann::json;

// The shortest text that reads back as v (1000000.0000001 is not printed as 1e+06).
std::string str(double v) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return error == std::errc() ? std::string(buffer, end) : std::string("?");
}

// Field access with messages that name the field path and what is allowed.
std::string allowedList(const std::vector<std::string>& names) {
  std::string allowed;
  for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
  return "allowed " + allowed;
}

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw UsageError(origin_ + ": field '" + field + "' " + what);
  }
  const json& at(const json& obj, const std::string& key, const std::string& path) const {
    if (!obj.is_object()) fail(path, "must be inside an object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(path, "is missing");
    return *it;
  }
  bool has(const json& obj, const std::string& key) const {
    return obj.is_object() && obj.contains(key);
  }
  // Strict schema: obj must be an object whose keys are all in `allowed`; an unknown key (a
  // typo would otherwise be ignored and its default used) is named with the nearest valid one.
  void onlyKeys(const json& obj, const std::string& path,
                std::initializer_list<const char*> allowed) const {
    onlyKeys(obj, path, std::vector<std::string>(allowed.begin(), allowed.end()));
  }
  void onlyKeys(const json& obj, const std::string& path,
                const std::vector<std::string>& allowed) const {
    if (!obj.is_object()) fail(path, "must be an object");
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      const std::string& key = it.key();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string nearest, list;
      std::size_t best = std::numeric_limits<std::size_t>::max();
      for (const std::string& a : allowed) {
        list += (list.empty() ? "" : ", ") + a;
        const std::size_t d = editDistance(key, a);
        if (d < best) best = d, nearest = a;
      }
      const std::string field = path.empty() ? excerpt(key) : path + "." + excerpt(key);
      if (best <= std::max<std::size_t>(2, key.size() / 3))
        fail(field, "is not a known field: did you mean '" + nearest + "'?");
      fail(field, "is not a known field: allowed " + list);
    }
  }
  static std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
        diagonal = up;
      }
    }
    return row[b.size()];
  }

  double number(const json& obj, const std::string& key, const std::string& path, double lo,
                double hi, bool loOpen = false, bool hiOpen = false) const {
    const json& v = at(obj, key, path);
    std::string range = loOpen ? "(" : "[";
    range += str(lo);
    range += ", ";
    range += str(hi);
    range += hiOpen ? ")" : "]";
    if (!v.is_number()) fail(path, "must be a number in " + range);
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(path, "must be finite");
    const bool okLo = loOpen ? x > lo : x >= lo, okHi = hiOpen ? x < hi : x <= hi;
    if (!okLo || !okHi) fail(path, "= " + str(x) + " is out of range: allowed " + range);
    return x;
  }
  int integer(const json& obj, const std::string& key, const std::string& path, long lo,
              long hi) const {
    return static_cast<int>(integer64(obj, key, path, lo, hi));
  }
  long long integer64(const json& obj, const std::string& key, const std::string& path,
                      long long lo, long long hi) const {
    const json& v = at(obj, key, path);
    // Appended piece by piece: GCC 12 misreads the chained operator+ here (-Wrestrict).
    std::string interval = "[";
    interval += std::to_string(lo);
    interval += ", ";
    interval += std::to_string(hi);
    interval += "]";
    if (!v.is_number_integer()) fail(path, "must be an integer in " + interval);
    const auto range = "is out of range: allowed " + interval;
    // Above the signed 64-bit range nlohmann stores an unsigned: compare it as one.
    if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi))
      fail(path, "= " + std::to_string(v.get<unsigned long long>()) + " " + range);
    const long long x = v.get<long long>();
    if (x < lo || x > hi) fail(path, "= " + std::to_string(x) + " " + range);
    return x;
  }
  std::string text(const json& obj, const std::string& key, const std::string& path) const {
    const json& v = at(obj, key, path);
    if (!v.is_string()) fail(path, "must be a string");
    return v.get<std::string>();
  }
  /// The index of the text among the allowed choices (refused naming them otherwise).
  std::size_t choice(const json& obj, const std::string& key, const std::string& path,
                     const std::vector<std::string>& allowed) const {
    return choice(at(obj, key, path), path, allowed);
  }
  std::size_t choice(const json& v, const std::string& path,
                     const std::vector<std::string>& allowed) const {
    if (!v.is_string()) fail(path, "must be a string: " + allowedList(allowed));
    const std::string t = v.get<std::string>();
    for (std::size_t i = 0; i < allowed.size(); ++i)
      if (allowed[i] == t) return i;
    fail(path, "is " + inQuotes(t) + ": " + allowedList(allowed));
  }
  Eigen::VectorXd vector(const json& obj, const std::string& key, const std::string& path,
                         long size, double lo = -1e300, double hi = 1e300) const {
    const json& v = at(obj, key, path);
    if (!v.is_array()) fail(path, "must be an array of " + std::to_string(size) + " numbers");
    if (static_cast<long>(v.size()) != size)
      fail(path, "has " + std::to_string(v.size()) + " entries, expected " + std::to_string(size));
    Eigen::VectorXd out(size);
    for (long i = 0; i < size; ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      if (!v[i].is_number()) fail(p, "must be a number");
      out[i] = v[i].get<double>();
      if (!std::isfinite(out[i])) fail(p, "must be finite");
      if (out[i] < lo || out[i] > hi)
        fail(p,
             "= " + str(out[i]) + " is out of range: allowed [" + str(lo) + ", " + str(hi) + "]");
    }
    return out;
  }

 private:
  std::string origin_;
};

// The sections of a scenario file, each into the spec (fields named by their path in messages).

// The rule that places a germ's nodes, as the scenario names it (for messages).
std::string ruleName(const apps::ExperimentSpec& s, int points) {
  return s.quadratureRule == ddp::QuadratureKind::Smolyak
             ? "quadrature.level " + std::to_string(s.sparseLevel)
             : "quadrature_points " + std::to_string(points);
}

// A Discretized family has polynomials up to its table's degree: an empirical sample of k
// distinct values carries rules of at most k points.
void requireRulePoints(const Reader& in, const std::string& field, const uq::RandomVariable& v,
                       int points, const std::string& rule) {
  if (points - 1 > v.family().maxDegree())
    in.fail(field, "(" + v.distributionName() + ") supports Gauss rules of at most " +
                       std::to_string(v.family().maxDegree() + 1) +
                       " points (its distinct values): " + rule + " needs " +
                       std::to_string(points));
}

// Where a parameter's distribution reaches: the interval the model is evaluated on, and what
// spans it (for the message).
struct Reach {
  double lo, hi;
  const char* what;
};

// Every quadrature node of a parameter (where the gPC propagation evaluates the model) and its
// bulk (a normal's mean +- 4.89 std: all but 1e-6 of its mass), and a bounded distribution's
// whole support (uniform, beta, triangular, empirical: the draws come from all of it), must lie
// in the model's domain, else the model is evaluated where it means nothing (a wheel base <= 0
// wrote NaN into the plan). Samples beyond a normal's bulk are redrawn
// (montecarlo::sampleParameters).
Reach parameterReach(const Reader& in, const std::string& field, const uq::RandomVariable& v,
                     const apps::ExperimentSpec& s, int points) {
  constexpr double kBulkStd = 4.891638475699;  // two-sided normal tail 1e-6
  // The 1-D rule whose nodes reach farthest: the tensor rule's, or the sparse grid's top level.
  auto farthestRule = [&] {
    return s.quadratureRule == ddp::QuadratureKind::Smolyak
               ? uq::sparseRule(v.family(), s.sparseLevel, s.sparseSequence)
               : uq::gaussQuadrature(v.family(), points);
  };
  switch (v.distribution()) {
    case uq::Distribution::Normal: {
      // The outermost node is at mean +- x_max std, beyond the bulk for more than 12 points.
      const uq::QuadratureRule rule = farthestRule();
      const double reach = std::max(kBulkStd, rule.nodes.cwiseAbs().maxCoeff()) * v.parameterB();
      return {v.parameterA() - reach, v.parameterA() + reach,
              "its quadrature nodes or mean +- 4.89 std"};
    }
    case uq::Distribution::Uniform:  // its nodes lie inside its support
      return {v.parameterA(), v.parameterB(), "its support or quadrature nodes"};
    case uq::Distribution::Beta:
      return {v.parameterA(), v.parameterB(), "its support [low, high]"};
    case uq::Distribution::Triangular:
      return {v.definition()[0], v.definition()[2], "its support [low, high]"};
    case uq::Distribution::Empirical:
      return {v.definition().front(), v.definition().back(), "its smallest or largest sample"};
    default:
      break;
  }
  // Every other distribution: its quadrature nodes and its bulk (all but 1e-6 of its mass).
  try {
    const uq::QuadratureRule nodes = farthestRule();
    return {std::min(v.quantile(5e-7), v.toPhysical(nodes.nodes.minCoeff())),
            std::max(v.quantile(1.0 - 5e-7), v.toPhysical(nodes.nodes.maxCoeff())),
            "its quadrature nodes or the quantiles 5e-7, 1 - 5e-7"};
  } catch (const std::exception& e) {
    in.fail(field, "(" + v.distributionName() +
                       "): its quadrature nodes or quantiles cannot be computed (" + e.what() +
                       ")");
  }
}

void checkParameterDomains(const Reader& in, const ddp::ParametricModel& model,
                           const apps::ExperimentSpec& s) {
  const auto names = model.parameterNames();
  for (int i = 0; i < model.parameterSize(); ++i) {
    const uq::RandomVariable& v = s.parameters[static_cast<std::size_t>(i)];
    const ddp::ParameterDomain domain = model.parameterDomain(i);
    const int points = s.quadraturePoints[static_cast<std::size_t>(i)];
    const std::string field = "parameters[" + std::to_string(i) + "]";
    const std::string rule = ruleName(s, points);
    requireRulePoints(in, field, v, points, rule);
    const Reach reach = parameterReach(in, field, v, s, points);
    if (!domain.contains(reach.lo) || !domain.contains(reach.hi)) {
      const std::string name = names[static_cast<std::size_t>(i)];
      in.fail(field, "(" + name + ") reaches " + name + " = " +
                         str(domain.contains(reach.lo) ? reach.hi : reach.lo) + " (" + reach.what +
                         ", with " + rule + "): the model needs " + str(domain.lower) + " < " +
                         name + " < " + str(domain.upper));
    }
  }
  // An uncertain initial state's family (an empirical sample's) must carry its rule too.
  const std::size_t dp = s.parameters.size();
  for (std::size_t i = 0; i < s.initialStates.size(); ++i) {
    const int points = s.quadraturePoints[dp + i];
    requireRulePoints(in, "initial_state_uncertainty[" + std::to_string(i) + "]",
                      s.initialStates[i].variable, points, ruleName(s, points));
  }
}

// A distribution's shape parameters (beta a and b, gamma's shape): below 10^-2 nearly all of
// the mass sits at the ends of the support (a - 1 = -1 in double from 1e-16 on, where the
// Jacobi and Laguerre families are not defined), beyond 10^4 it is a normal to 1e-2 and its
// quantiles cost seconds.
constexpr double kMinShape = 1e-2, kMaxShape = 1e4;
// The least share of its parent normal's mass a truncated normal's [low, high] must hold: a
// sliver in the far tail is a point mass that the discretization cannot resolve.
constexpr double kMinTruncatedMass = 1e-6;

// What a distribution without spread is told (the parameter's or the initial state's words).
std::string noSpread(const std::string& own) {
  return own == "state" ? " (no spread: an offset known exactly belongs in x0)"
                        : " (no spread: a parameter known exactly is no uncertain input; give "
                          "it the spread of its uncertainty)";
}

uq::RandomVariable readNormal(const Reader& in, const json& p, const std::string& path,
                              const std::string& own) {
  if (in.has(p, "variance") && in.has(p, "std"))
    in.fail(path, "gives both 'variance' and 'std': give one");
  const double mean = in.number(p, "mean", path + ".mean", -1e300, 1e300);
  const char* key = in.has(p, "variance") ? "variance" : "std";
  if (!in.has(p, "variance") && !in.has(p, "std"))
    in.fail(path, "is normal: give 'variance' or 'std'");
  const double value = in.number(p, key, path + "." + key, 0.0, 1e300);
  if (value == 0.0)
    in.fail(path + "." + key, "= 0 is out of range: allowed (0, 1e+300]" + noSpread(own));
  return uq::RandomVariable::normal(mean, key == std::string("std") ? value : std::sqrt(value));
}

uq::RandomVariable readUniform(const Reader& in, const json& p, const std::string& path,
                               const std::string& own) {
  if ((in.has(p, "mean") || in.has(p, "delta")) && (in.has(p, "low") || in.has(p, "high")))
    in.fail(path, "mixes 'mean'/'delta' with 'low'/'high': give one pair");
  double low, high;
  if (in.has(p, "delta") || in.has(p, "mean")) {
    const double mean = in.number(p, "mean", path + ".mean", -1e300, 1e300);
    const double delta = in.number(p, "delta", path + ".delta", 0.0, 1e300);
    low = mean - delta;
    high = mean + delta;
    if (!(high > low))
      in.fail(path + ".delta", "= " + str(delta) + " is out of range: allowed (0, 1e+300]" +
                                   (delta > 0.0 ? ", and large enough that mean - delta < mean + "
                                                  "delta in double"
                                                : "") +
                                   noSpread(own));
  } else {
    low = in.number(p, "low", path + ".low", -1e300, 1e300);
    high = in.number(p, "high", path + ".high", low, 1e300);
    if (!(high > low))
      in.fail(path + ".high", "= " + str(high) + " must be greater than " + path +
                                  ".low = " + str(low) + noSpread(own));
  }
  return uq::RandomVariable::uniform(low, high);
}

// The share of N(mean, std^2) in [low, high], in full precision in either tail.
double normalMass(double mean, double std, double low, double high) {
  const double a = (low - mean) / std, b = (high - mean) / std, r = 1.0 / std::sqrt(2.0);
  if (a > 0.0) return 0.5 * (std::erfc(a * r) - std::erfc(b * r));
  if (b < 0.0) return 0.5 * (std::erfc(-b * r) - std::erfc(-a * r));
  return 1.0 - 0.5 * std::erfc(b * r) - 0.5 * std::erfc(-a * r);
}

uq::RandomVariable readTruncatedNormal(const Reader& in, const json& p, const std::string& path) {
  const double mean = in.number(p, "mean", path + ".mean", -1e300, 1e300);
  const double std = in.number(p, "std", path + ".std", 0.0, 1e300, true);
  const double low = in.number(p, "low", path + ".low", -1e300, 1e300);
  const double high = in.number(p, "high", path + ".high", -1e300, 1e300);
  if (!(high > low))
    in.fail(path + ".high",
            "= " + str(high) + " must be greater than " + path + ".low = " + str(low));
  const double mass = normalMass(mean, std, low, high);
  if (!(mass >= kMinTruncatedMass))
    in.fail(path, "(truncated_normal): [low, high] = [" + str(low) + ", " + str(high) + "] holds " +
                      str(mass) + " of the parent normal's mass (mean " + str(mean) + ", std " +
                      str(std) + "): at least " + str(kMinTruncatedMass) +
                      " is needed (an interval in the far tail is a point mass the "
                      "discretization cannot resolve: move mean and std to it)");
  return uq::RandomVariable::truncatedNormal(mean, std, low, high);
}

// The distributions beyond normal and uniform: their defining numbers, each checked against its
// range by the reader (the message names the field and its exact value); the library's
// constructor checks the relations between them.
uq::RandomVariable readOtherDistribution(const Reader& in, const json& p, const std::string& path,
                                         const std::string& dist) {
  const auto number = [&](const char* key, double lo = -1e300, double hi = 1e300,
                          bool loOpen = false) {
    return in.number(p, key, path + "." + key, lo, hi, loOpen);
  };
  if (dist == "lognormal") {
    const double mu = number("mu");
    return uq::RandomVariable::lognormal(mu, number("sigma", 0.0, 2.0, true));
  } else if (dist == "truncated_normal") {
    return readTruncatedNormal(in, p, path);
  } else if (dist == "triangular") {
    const double low = number("low"), mode = number("mode");
    return uq::RandomVariable::triangular(low, mode, number("high"));
  } else if (dist == "weibull") {
    const double shape = number("shape", 0.5, 50.0);
    return uq::RandomVariable::weibull(shape, number("scale", 0.0, 1e300, true));
  } else if (dist == "beta") {
    const double a = number("a", kMinShape, kMaxShape), b = number("b", kMinShape, kMaxShape);
    const double low = number("low");
    return uq::RandomVariable::beta(a, b, low, number("high"));
  } else if (dist == "gamma") {
    const double shape = number("shape", kMinShape, kMaxShape);
    return uq::RandomVariable::gamma(shape, number("scale", 0.0, 1e300, true));
  }
  // empirical
  const json& values = p.contains("samples") ? p["samples"] : json();
  if (!values.is_array() || values.size() < 2 || values.size() > 1000000)
    in.fail(path + ".samples", "must be an array of 2 .. 10^6 numbers");
  std::vector<double> samples;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!values[k].is_number())
      in.fail(path + ".samples[" + std::to_string(k) + "]", "must be a number");
    samples.push_back(values[k].get<double>());
  }
  return uq::RandomVariable::empirical(std::move(samples));
}

// The distribution of a parameter or an initial-state offset: the object p at `path`, which may
// hold `own` keys (its name or state) besides the distribution's.
uq::RandomVariable readDistribution(const Reader& in, const json& p, const std::string& path,
                                    const std::string& own) {
  static const std::map<std::string, std::vector<std::string>> kKeys = {
      {"normal", {"mean", "variance", "std"}},
      {"uniform", {"low", "high", "mean", "delta"}},
      {"lognormal", {"mu", "sigma"}},
      {"truncated_normal", {"mean", "std", "low", "high"}},
      {"triangular", {"low", "mode", "high"}},
      {"weibull", {"shape", "scale"}},
      {"beta", {"a", "b", "low", "high"}},
      {"gamma", {"shape", "scale"}},
      {"empirical", {"samples"}}};
  const std::string dist = in.text(p, "distribution", path + ".distribution");
  const auto keys = kKeys.find(dist);
  if (keys == kKeys.end())
    in.fail(path + ".distribution",
            "is " + inQuotes(dist) +
                ": allowed normal, uniform, lognormal, truncated_normal, triangular, weibull, "
                "beta, gamma, empirical");
  std::vector<std::string> allowed{own, "distribution"};
  allowed.insert(allowed.end(), keys->second.begin(), keys->second.end());
  in.onlyKeys(p, path, allowed);
  if (dist == "normal") return readNormal(in, p, path, own);
  if (dist == "uniform") return readUniform(in, p, path, own);
  try {
    return readOtherDistribution(in, p, path, dist);
  } catch (const UsageError&) {
    throw;  // a field's own message
  } catch (const std::invalid_argument& e) {
    in.fail(path, std::string("(") + dist + "): " + e.what());
  } catch (const std::exception& e) {
    in.fail(path, std::string("(") + dist + "): cannot be computed in double: " + e.what());
  }
}

void parseParameters(const Reader& in, const json& root, const ddp::ParametricModel& model,
                     apps::ExperimentSpec& s) {
  const int dp = model.parameterSize();
  // Uncertain parameters, in the model's order.
  const json& params = in.at(root, "parameters", "parameters");
  if (!params.is_array() || static_cast<int>(params.size()) != dp)
    in.fail("parameters", "must be an array of " + std::to_string(dp) + " parameter objects");
  const auto names = model.parameterNames();
  for (int i = 0; i < dp; ++i) {
    const std::string path = "parameters[" + std::to_string(i) + "]";
    const json& p = params[static_cast<std::size_t>(i)];
    if (!p.is_object()) in.fail(path, "must be an object");
    const std::string name = in.text(p, "name", path + ".name");
    if (name != names[static_cast<std::size_t>(i)])
      in.fail(path + ".name",
              "is " + inQuotes(name) + ", expected '" + names[static_cast<std::size_t>(i)] + "'");
    s.parameters.push_back(readDistribution(in, p, path, "name"));
  }
  // Uncertain initial states: offsets added to x0, one germ each after the parameters'.
  if (in.has(root, "initial_state_uncertainty")) {
    const json& list = root["initial_state_uncertainty"];
    const auto stateNames = model.stateNames();
    if (!list.is_array())
      in.fail("initial_state_uncertainty", "must be an array of {state, distribution, ...}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = "initial_state_uncertainty[" + std::to_string(i) + "]";
      const json& p = list[i];
      if (!p.is_object()) in.fail(path, "must be an object");
      const std::string name = in.text(p, "state", path + ".state");
      const auto it = std::find(stateNames.begin(), stateNames.end(), name);
      if (it == stateNames.end())
        in.fail(path + ".state", "is " + inQuotes(name) + ": " + allowedList(stateNames));
      const int index = static_cast<int>(it - stateNames.begin());
      for (const ddp::UncertainInitialState& other : s.initialStates)
        if (other.stateIndex == index) in.fail(path + ".state", "'" + name + "' is given twice");
      uq::RandomVariable offset = readDistribution(in, p, path, "state");
      if (!(offset.variance() > 0.0))
        in.fail(path, "has no spread (variance 0): an offset known exactly belongs in x0");
      // An offset is in the state's units, added to x0: it must stay within the state range.
      const double reach =
          std::max(std::abs(offset.quantile(5e-7)), std::abs(offset.quantile(1 - 5e-7)));
      if (!(reach <= kMaxState))
        in.fail(path, "reaches |offset| = " + str(reach) + ": allowed up to " + str(kMaxState));
      s.initialStates.push_back({index, std::move(offset)});
    }
  }
  const int germs = dp + static_cast<int>(s.initialStates.size());
  // A rule of q points per germ is exact to degree 2q - 1: the Galerkin projection of degree r
  // needs q >= r + 1 (fewer points make the basis singular on the rule: with 1 point and r = 2 a
  // plan "converged" to a heading mean of 6e4 rad).
  if (in.has(root, "quadrature")) {
    const json& qd = root["quadrature"];
    in.onlyKeys(qd, "quadrature", {"rule", "level", "sequence", "nested"});
    if (in.choice(qd, "rule", "quadrature.rule", {"tensor", "smolyak"}) == 1) {
      if (in.has(root, "quadrature_points"))
        in.fail("quadrature_points", "applies to the tensor rule: quadrature.rule is smolyak");
      s.quadratureRule = ddp::QuadratureKind::Smolyak;
      // A level-L grid is exact to total degree 2L - 1: the projection of degree r needs L > r.
      s.sparseLevel =
          in.has(qd, "level")
              ? static_cast<int>(in.integer(qd, "level", "quadrature.level", s.degree + 1, 12))
              : s.degree + 1;
      if (s.sparseLevel <= s.degree)
        in.fail("quadrature.level",
                "= " + std::to_string(s.sparseLevel) +
                    " must be at least order + 1 = " + std::to_string(s.degree + 1));
      if (in.has(qd, "nested"))
        in.fail("quadrature.nested",
                "is replaced by quadrature.sequence: nested (the default: Genz-Keister and "
                "Gauss-Patterson rules), gauss or clenshaw_curtis");
      if (in.has(qd, "sequence"))
        s.sparseSequence = static_cast<uq::SparseSequence>(
            in.choice(qd, "sequence", "quadrature.sequence", kSequenceNames));
      // The largest 1-D rule per germ: L Gauss points, or the nested rule's points.
      s.quadraturePoints.clear();
      const auto sequence = s.sparseSequence;
      for (const uq::RandomVariable& v : s.parameters)
        s.quadraturePoints.push_back(uq::sparseRulePoints(v.family(), s.sparseLevel, sequence));
      for (const ddp::UncertainInitialState& x : s.initialStates)
        s.quadraturePoints.push_back(
            uq::sparseRulePoints(x.variable.family(), s.sparseLevel, sequence));
      checkParameterDomains(in, model, s);
      return;
    }
    if (in.has(qd, "level") || in.has(qd, "sequence") || in.has(qd, "nested"))
      in.fail("quadrature", "level and sequence apply to rule smolyak only");
  }
  if (in.has(root, "quadrature_points")) {
    const int q = in.integer(root, "quadrature_points", "quadrature_points", 1, 40);
    if (q <= s.degree)
      in.fail("quadrature_points", "= " + std::to_string(q) + " must be at least order + 1 = " +
                                       std::to_string(s.degree + 1));
    s.quadraturePoints.assign(static_cast<std::size_t>(germs), q);
  } else {
    s.quadraturePoints.assign(static_cast<std::size_t>(germs),
                              std::max(ddp::GpcSettings::kDefaultQuadraturePoints, s.degree + 1));
  }
  checkParameterDomains(in, model, s);
}

void parseObstacles(const Reader& in, const json& root, apps::ExperimentSpec& s) {
  const int dim = static_cast<int>(s.positions.size());
  const json& obstacles = in.at(root, "obstacles", "obstacles");
  if (!obstacles.is_array() || obstacles.empty())
    in.fail("obstacles", "must be a non-empty array of obstacles");
  // Every obstacle is a constraint row at every knot of every solve.
  if (obstacles.size() > 1000)
    in.fail("obstacles", "has " + std::to_string(obstacles.size()) + " entries: at most 1000");
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    const std::string path = "obstacles[" + std::to_string(o) + "]";
    in.onlyKeys(obstacles[o], path, {"center", "radius"});
    ddp::BallObstacle b;
    b.center = in.vector(obstacles[o], "center", path + ".center", dim, -kMaxState, kMaxState);
    b.radius = in.number(obstacles[o], "radius", path + ".radius", 0.0, 1e6, true);
    if ((s.positionOf(s.x0) - b.center).norm() <= b.radius)
      in.fail(path, "contains the start x0: no collision-free start");
    if ((s.positionOf(s.goal) - b.center).norm() <= b.radius)
      in.fail(path, "contains the goal x_goal: the task cannot be completed");
    s.obstacles.push_back(b);
  }
}

void parseStateBounds(const Reader& in, const json& root, const ddp::ParametricModel& model,
                      apps::ExperimentSpec& s) {
  if (in.has(root, "state_bounds")) {
    const json& bounds = root["state_bounds"];
    if (!bounds.is_array()) in.fail("state_bounds", "must be an array of bound objects");
    const auto stateNames = model.stateNames();
    for (std::size_t b = 0; b < bounds.size(); ++b) {
      const std::string path = "state_bounds[" + std::to_string(b) + "]";
      in.onlyKeys(bounds[b], path, {"state", "lower", "upper"});
      ddp::StateBound bound;
      bound.state = static_cast<int>(in.choice(bounds[b], "state", path + ".state", stateNames));
      const std::string& name = stateNames[static_cast<std::size_t>(bound.state)];
      bound.lower = in.number(bounds[b], "lower", path + ".lower", -1e300, 1e300);
      bound.upper = in.number(bounds[b], "upper", path + ".upper", -1e300, 1e300);
      if (!(bound.upper > bound.lower))
        in.fail(path + ".upper", "= " + str(bound.upper) + " must be greater than " + path +
                                     ".lower = " + str(bound.lower));
      const double start = s.meanInitialState()[bound.state];
      if (start < bound.lower || start > bound.upper)
        in.fail(path, "excludes the start x0" +
                          std::string(s.initialStates.empty()
                                          ? ""
                                          : " + the mean of initial_state_uncertainty") +
                          " (" + name + " = " + str(start) + ", outside [" + str(bound.lower) +
                          ", " + str(bound.upper) + "])");
      for (std::size_t c = 0; c < s.stateBounds.size(); ++c)
        if (s.stateBounds[c].state == bound.state)
          in.fail(path + ".state", "'" + name + "' is bounded twice (also state_bounds[" +
                                       std::to_string(c) + "]): give one bound per state");
      s.stateBounds.push_back(bound);
    }
  }
}

void parseCostAndControls(const Reader& in, const json& root, apps::ExperimentSpec& s) {
  const int n = s.model->stateSize(), m = s.model->controlSize();
  const json& cost = in.at(root, "cost", "cost");
  in.onlyKeys(cost, "cost",
              {"state_weight", "terminal_weight", "control_weight", "control_reference"});
  s.stateWeight = in.vector(cost, "state_weight", "cost.state_weight", n, 0.0).asDiagonal();
  s.terminalWeight =
      in.vector(cost, "terminal_weight", "cost.terminal_weight", n, 0.0).asDiagonal();
  const Eigen::VectorXd r = in.vector(cost, "control_weight", "cost.control_weight", m, 0.0);
  if ((r.array() <= 0.0).any())
    in.fail("cost.control_weight", "entries must be > 0 (R positive definite)");
  s.controlWeight = r.asDiagonal();
  if (in.has(cost, "control_reference"))
    s.controlReference =
        in.vector(cost, "control_reference", "cost.control_reference", m, -kMaxState, kMaxState);

  const json& bounds = in.at(root, "control_bounds", "control_bounds");
  in.onlyKeys(bounds, "control_bounds", {"lower", "upper"});
  // Controls beyond 10^6 are no experiment (their squares in the cost near the overflow).
  s.controlLower = in.vector(bounds, "lower", "control_bounds.lower", m, -kMaxState, kMaxState);
  s.controlUpper = in.vector(bounds, "upper", "control_bounds.upper", m, -kMaxState, kMaxState);
  for (int i = 0; i < m; ++i)
    if (s.controlLower[i] > s.controlUpper[i])
      in.fail("control_bounds.upper[" + std::to_string(i) + "]", "must be >= control_bounds.lower");
  s.initialControl = in.has(root, "initial_control")
                         ? in.vector(root, "initial_control", "initial_control", m)
                         : Eigen::VectorXd::Zero(m);
  s.safeControl = in.has(root, "safe_control") ? in.vector(root, "safe_control", "safe_control", m)
                                               : Eigen::VectorXd::Zero(m);
  const auto requireWithinBounds = [&](const Eigen::VectorXd& u, const std::string& field) {
    for (int i = 0; i < m; ++i)
      if (u[i] < s.controlLower[i] || u[i] > s.controlUpper[i])
        in.fail(field + "[" + std::to_string(i) + "]",
                "= " + str(u[i]) + " is outside the control bounds [" + str(s.controlLower[i]) +
                    ", " + str(s.controlUpper[i]) + "]");
  };
  // Both default to 0: a box that excludes 0 needs them given.
  requireWithinBounds(s.initialControl, "initial_control");
  requireWithinBounds(s.safeControl, "safe_control");
}

void parseSolver(const Reader& in, const json& root, apps::ExperimentSpec& s) {
  // s(p) refreshes: the spec's defaults (the open-loop plan at every accepted step, each
  // receding-horizon solve once); every_subproblem converged at fewer seeds.
  using Refresh = ddp::SolverOptions::ConstantsRefresh;
  if (in.has(root, "solver")) {
    const json& sv = root["solver"];
    in.onlyKeys(sv, "solver",
                {"open_loop_max_iterations",
                 "mpc_max_iterations",
                 "mpc_first_max_iterations",
                 "stationarity_tolerance",
                 "mpc_stationarity_tolerance",
                 "mpc_warm_start_multipliers",
                 "mpc_warm_start_penalties",
                 "mpc_keep_feasibility",
                 "constraint_tolerance",
                 "mpc_plan_before_start",
                 "mpc_constraint_tolerance",
                 "mpc_constraint_margin",
                 "mpc_max_wall_time",
                 "penalty_init",
                 "mpc_refresh_s_every_step",
                 "open_loop_refresh_s",
                 "back_off",
                 "mpc_anytime",
                 "mpc_plan_selection",
                 "mpc_restart",
                 "baseline_plan_selection"});
    if (in.has(sv, "open_loop_max_iterations"))
      s.openLoopSolver.maxIterations =
          in.integer(sv, "open_loop_max_iterations", "solver.open_loop_max_iterations", 1, 100000);
    if (in.has(sv, "mpc_max_iterations"))
      s.mpcSolver.maxIterations =
          in.integer(sv, "mpc_max_iterations", "solver.mpc_max_iterations", 1, 100000);
    if (in.has(sv, "mpc_first_max_iterations"))
      s.mpcFirstMaxIterations =
          in.integer(sv, "mpc_first_max_iterations", "solver.mpc_first_max_iterations", 1, 100000);
    if (in.has(sv, "stationarity_tolerance"))
      s.openLoopSolver.stationarityTolerance = s.mpcSolver.stationarityTolerance =
          in.number(sv, "stationarity_tolerance", "solver.stationarity_tolerance", 0.0, 1.0, true);
    if (in.has(sv, "mpc_stationarity_tolerance"))
      s.mpcSolver.stationarityTolerance = in.number(
          sv, "mpc_stationarity_tolerance", "solver.mpc_stationarity_tolerance", 0.0, 1.0, true);
    auto flag = [&](const char* key, bool& target) {
      if (!in.has(sv, key)) return;
      const json& v = sv[key];
      if (!v.is_boolean()) in.fail(std::string("solver.") + key, "must be true or false");
      target = v.get<bool>();
    };
    flag("mpc_warm_start_multipliers", s.mpcWarmStartMultipliers);
    flag("mpc_warm_start_penalties", s.mpcWarmStartPenalties);
    flag("mpc_keep_feasibility", s.mpcSolver.keepFeasibility);
    flag("back_off", s.backOff);
    flag("mpc_anytime", s.mpcAnytime);
    flag("mpc_plan_selection", s.mpcSelectPlans);
    flag("mpc_restart", s.mpcRestart);
    flag("baseline_plan_selection", s.baselineSelectPlans);
    if (in.has(sv, "open_loop_refresh_s"))
      s.openLoopSolver.refreshConstants =
          in.choice(sv, "open_loop_refresh_s", "solver.open_loop_refresh_s",
                    {"every_step", "every_subproblem"}) == 0
              ? Refresh::EveryStep
              : Refresh::EverySubproblem;
    bool everyStep = false;
    flag("mpc_refresh_s_every_step", everyStep);
    if (everyStep) s.mpcSolver.refreshConstants = Refresh::EveryStep;
    if (in.has(sv, "constraint_tolerance")) {
      const double tol =
          in.number(sv, "constraint_tolerance", "solver.constraint_tolerance", 0.0, 1.0, true);
      s.openLoopSolver.constraintTolerance = s.mpcSolver.constraintTolerance = tol;
    }
    flag("mpc_plan_before_start", s.mpcPlanBeforeStart);
    if (in.has(sv, "mpc_constraint_tolerance"))
      s.mpcSolver.constraintTolerance = in.number(
          sv, "mpc_constraint_tolerance", "solver.mpc_constraint_tolerance", 0.0, 1.0, true);
    if (in.has(sv, "mpc_max_wall_time"))
      s.mpcSolver.maxWallTime =
          in.number(sv, "mpc_max_wall_time", "solver.mpc_max_wall_time", 0.0, 10.0);
    if (in.has(sv, "mpc_constraint_margin"))
      s.mpcConstraintMargin =
          in.number(sv, "mpc_constraint_margin", "solver.mpc_constraint_margin", 0.0, 1.0);
    if (in.has(sv, "penalty_init"))
      s.openLoopSolver.penaltyInit = s.mpcSolver.penaltyInit =
          in.number(sv, "penalty_init", "solver.penalty_init", 1e-6, 1e6, true);
  }
}

void parseChanceConstraint(const Reader& in, const json& root, apps::ExperimentSpec& s) {
  if (!in.has(root, "chance_constraint")) return;
  const json& c = root["chance_constraint"];
  in.onlyKeys(c, "chance_constraint", {"form", "bound_order"});
  if (in.has(c, "form"))
    s.obstacleForm = in.choice(c, "form", "chance_constraint.form", {"distance", "squared"}) == 0
                         ? ddp::ObstacleForm::Distance
                         : ddp::ObstacleForm::Squared;
  if (in.has(c, "bound_order")) {
    const long order = in.integer(c, "bound_order", "chance_constraint.bound_order", 0, 1000000);
    if (order == 1 || order > ddp::GpcChanceConstraints::kMaxBoundOrder)
      in.fail("chance_constraint.bound_order",
              "= " + std::to_string(order) + " is out of range: 0 (lambda_max itself) or 2.." +
                  std::to_string(ddp::GpcChanceConstraints::kMaxBoundOrder));
    s.lambdaBoundOrder = static_cast<int>(order);
  }
}

// "method_variant": "paper" switches every addition to the paper's method off, whatever the
// file's own keys for them say (docs/algorithms.md lists them): no guide, no state bounds, the
// plain radii, no plan selection or anytime rule, s(p) by plain Monte Carlo recomputed and
// jumped at every refresh, the Mahalanobis distance without a variance floor, lambda_max itself
// in the squared form.
bool parseMethodVariant(const Reader& in, const json& root, apps::ExperimentSpec& s) {
  if (!in.has(root, "method_variant")) return false;
  s.methodVariant = in.text(root, "method_variant", "method_variant");
  if (s.methodVariant != "gpcddp" && s.methodVariant != "paper")
    in.fail("method_variant", "is " + inQuotes(s.methodVariant) + ": allowed gpcddp, paper");
  return s.methodVariant == "paper";
}

// The variant's settings are applied where each section is read, so that the checks that follow
// (start and goal outside the grown obstacles, the bounds' width) see the settings in force.
void applyPaperSolver(apps::ExperimentSpec& s) {
  s.stateBounds.clear();
  s.backOff = false;
  s.mpcConstraintMargin = 0.0;
  s.mpcAnytime = false;
  s.mpcSelectPlans = false;
  s.mpcRestart = false;
  s.baselineSelectPlans = false;
  s.obstacleForm = ddp::ObstacleForm::Squared;
  s.lambdaBoundOrder = 0;
}

void applyPaperScaling(apps::ExperimentSpec& s) {
  s.scaling = apps::ScalingSource::MonteCarlo;
  s.scalingOptions.sampling = montecarlo::GermSampling::Random;
  s.scalingOptions.reuseTolerance = 0.0;
  s.scalingOptions.varianceFloor = 0.0;
  s.scalingRelaxation = 1.0;
}

// A guide whose planning grid has too many cells: by the field that makes it so (a clearance
// pads the grid on every side, so 1000 m exceed the grid at any resolution the layout allows).
[[noreturn]] void refuseGuideGrid(const Reader& in, const apps::ExperimentSpec& s,
                                  const std::string& why) {
  const mpc::GuidePathSettings& g = s.guideSettings;
  mpc::GuidePathSettings bare = g;
  bare.clearance = 0.0;
  const Eigen::VectorXd start = s.positionOf(s.x0), goal = s.positionOf(s.goal);
  const double cells = mpc::GuidePath::gridCells(start, goal, s.obstacles, g);
  if (g.clearance > 0.0 &&
      mpc::GuidePath::gridCells(start, goal, s.obstacles, bare) <= double(g.maxCells))
    in.fail("guide.clearance",
            "= " + str(g.clearance) + " pads the planning grid by " + str(g.clearance) +
                " m on every side: at guide.resolution = " + str(g.resolution) + " it would have " +
                str(cells) + " cells, more than the " + std::to_string(g.maxCells) +
                " allowed (a smaller clearance fits)");
  in.fail("guide.resolution",
          "= " + str(g.resolution) + " is too fine for this layout (" + why + ")");
}

// The guide path is part of the default gPC MPC: it changes a cycle's target only where the
// straight line to the goal is blocked (guideTarget), so it is planned unless the scenario
// switches it off. A scenario without a "guide" section whose layout has no path keeping the
// default clearance gets the path that keeps what the gaps allow (clearance 0); a layout with no
// collision-free path at all is refused: its goal cannot be reached.
void parseGuide(const Reader& in, const json& root, apps::ExperimentSpec& s, bool planPath) {
  const bool given = in.has(root, "guide");
  bool enabled = true;
  // Which receding-horizon methods follow it (default: the gPC MPC; the paper's deterministic
  // baseline tracks the goal unless asked to follow).
  bool forGpc = true, forDeterministic = false;
  if (given) {
    const json& g = root["guide"];
    in.onlyKeys(g, "guide", {"enabled", "methods", "clearance", "resolution", "lookahead"});
    if (in.has(g, "enabled")) {
      if (!g["enabled"].is_boolean()) in.fail("guide.enabled", "must be true or false");
      enabled = g["enabled"].get<bool>();
    }
    if (in.has(g, "clearance"))
      s.guideSettings.clearance = in.number(g, "clearance", "guide.clearance", 0.0, 1e3);
    if (in.has(g, "methods")) {
      const std::vector<std::string> allowed{"gpc_mpc_cddp", "mpc_cddp"};
      const json& methods = g["methods"];
      if (!methods.is_array() || methods.empty() || methods.size() > allowed.size())
        in.fail("guide.methods",
                "must be a non-empty array of distinct method names: " + allowedList(allowed));
      forGpc = forDeterministic = false;
      for (std::size_t i = 0; i < methods.size(); ++i) {
        const std::string field = "guide.methods[" + std::to_string(i) + "]";
        bool& follows = (in.choice(methods[i], field, allowed) == 0) ? forGpc : forDeterministic;
        if (follows) in.fail(field, "names '" + methods[i].get<std::string>() + "' a second time");
        follows = true;
      }
    }
    if (in.has(g, "resolution"))
      s.guideSettings.resolution = in.number(g, "resolution", "guide.resolution", 1e-3, 1.0);
    if (in.has(g, "lookahead"))
      s.guideSettings.lookahead = in.number(g, "lookahead", "guide.lookahead", 0.0, 1e6);
  }
  if (!enabled || !planPath) return;
  // A default guide on a layout too large for its grid plans on a coarser one instead.
  auto plan = [&] {
    for (;;) try {
        return apps::makeGuidePath(s);
      } catch (const std::invalid_argument& e) {
        if (given || s.guideSettings.resolution > 1e6) refuseGuideGrid(in, s, e.what());
        s.guideSettings.resolution *= 2.0;
      }
  };
  std::shared_ptr<const mpc::GuidePath> path = plan();
  if (!path && !given) {
    s.guideSettings.clearance = 0.0;
    path = plan();
    if (!path)
      in.fail("x_goal",
              "cannot be reached from x0: no collision-free path around the obstacles "
              "(on a grid of resolution " +
                  str(s.guideSettings.resolution) + " m)");
  }
  if (!path)
    in.fail("guide",
            "finds no path from x0 to x_goal that keeps guide.clearance = " +
                str(s.guideSettings.clearance) +
                " from the obstacles at guide.resolution = " + str(s.guideSettings.resolution) +
                " (a finer resolution or a smaller clearance may find one)");
  if (forGpc) s.guidePath = path;
  if (forDeterministic) s.deterministicGuidePath = path;
}

// A goal farther along the way (the guide path, else the straight line) than the model's top
// speed at the mean parameters covers in N dt: no controller can arrive, so the run is refused
// before it starts.
void requireReachableWithinHorizon(const Reader& in, const apps::ExperimentSpec& s) {
  const double top = s.model->maxSpeed(s.meanParameters(), s.controlLower, s.controlUpper);
  if (!std::isfinite(top)) return;
  const auto& guide = s.anyGuidePath();
  const double way =
      guide ? guide->length() : (s.positionOf(s.goal) - s.positionOf(s.meanInitialState())).norm();
  const double time = s.horizon * s.dt;
  if (way > top * time)
    in.fail("x_goal", "is out of reach within N = " + std::to_string(s.horizon) + " knots (" +
                          str(time) + " s) at the model's limits: the way there is " + str(way) +
                          " m long and the model's top speed within control_bounds is " + str(top) +
                          " m/s at the mean parameters, " + str(top * time) +
                          " m in N dt (N must be at least " +
                          std::to_string(static_cast<long>(std::ceil(way / (top * s.dt)))) +
                          " knots)");
}

// The planners narrow each bound by their constraint tolerance or margin
// (ddp::tightenedStateBounds) and grow the obstacles by it: every bound must be wider than twice
// it, and the start inside every narrowed bound and outside every grown obstacle, the goal
// outside every grown obstacle.
void checkAgainstMargins(const Reader& in, const apps::ExperimentSpec& s) {
  const double tolerance = std::max(s.openLoopSolver.constraintTolerance, s.mpcMargin());
  for (std::size_t b = 0; b < s.stateBounds.size(); ++b)
    if (!(s.stateBounds[b].upper - s.stateBounds[b].lower > 2.0 * tolerance))
      in.fail("state_bounds[" + std::to_string(b) + "]",
              "must be wider than twice the solvers' constraint tolerance or margin " +
                  str(tolerance) + " (upper - lower > " + str(2.0 * tolerance) + ")");
  // Start and goal outside the grown obstacles. With uncertain initial states, the mean start
  // (draws inside an obstacle count as collisions).
  const Eigen::VectorXd start = s.positionOf(s.meanInitialState()), goal = s.positionOf(s.goal);
  const std::string startName = s.initialStates.empty()
                                    ? "the start x0"
                                    : "the mean start x0 + the mean of initial_state_uncertainty";
  // The start must satisfy the narrowed bounds as it must lie outside the grown obstacles: a
  // quadrotor started tilted past them begins in violation of its chance constraints.
  for (std::size_t b = 0; b < s.stateBounds.size(); ++b) {
    const ddp::StateBound& bound = s.stateBounds[b];
    const double lo = bound.lower + tolerance, hi = bound.upper - tolerance;
    const double x = s.meanInitialState()[bound.state];
    if (x < lo || x > hi)
      in.fail("state_bounds[" + std::to_string(b) + "]",
              "narrowed by the solvers' constraint tolerance or margin " + str(tolerance) +
                  " to [" + str(lo) + ", " + str(hi) + "] excludes " + startName + " (" +
                  s.model->stateNames()[static_cast<std::size_t>(bound.state)] + " = " + str(x) +
                  ")");
  }
  for (std::size_t o = 0; o < s.obstacles.size(); ++o) {
    const double grown = s.obstacles[o].radius + tolerance;
    const std::string path = "obstacles[" + std::to_string(o) + "]";
    if ((start - s.obstacles[o].center).norm() <= grown)
      in.fail(path, "grown by the solvers' constraint tolerance or margin " + str(tolerance) +
                        " (radius " + str(grown) + ") contains " + startName);
    if ((goal - s.obstacles[o].center).norm() <= grown)
      in.fail(path, "grown by the solvers' constraint tolerance or margin " + str(tolerance) +
                        " (radius " + str(grown) + ") contains the goal x_goal");
  }
}

void parseScaling(const Reader& in, const json& root, apps::ExperimentSpec& s, bool paper) {
  if (!in.has(root, "scaling")) return;
  const json& sp = root["scaling"];
  in.onlyKeys(sp, "scaling",
              {"source", "samples", "sampling", "randomizations", "reuse_tolerance",
               "variance_floor", "relaxation", "open_loop_samples"});
  s.scaling = in.choice(sp, "source", "scaling.source",
                        {scalingSourceName(apps::ScalingSource::Gaussian),
                         scalingSourceName(apps::ScalingSource::MonteCarlo)}) == 0
                  ? apps::ScalingSource::Gaussian
                  : apps::ScalingSource::MonteCarlo;
  montecarlo::MonteCarloScalingOptions& o = s.scalingOptions;
  if (in.has(sp, "sampling"))
    o.sampling = in.choice(sp, "sampling", "scaling.sampling",
                           {germSamplingName(montecarlo::GermSampling::ScrambledSobol),
                            germSamplingName(montecarlo::GermSampling::Random)}) == 0
                     ? montecarlo::GermSampling::ScrambledSobol
                     : montecarlo::GermSampling::Random;
  if (in.has(sp, "samples")) o.samples = in.integer(sp, "samples", "scaling.samples", 100, 1000000);
  if (in.has(sp, "randomizations"))
    o.randomizations =
        static_cast<int>(in.integer(sp, "randomizations", "scaling.randomizations", 2, 1024));
  if (in.has(sp, "reuse_tolerance"))
    o.reuseTolerance = in.number(sp, "reuse_tolerance", "scaling.reuse_tolerance", 0.0, 0.1);
  if (in.has(sp, "relaxation"))
    s.scalingRelaxation = in.number(sp, "relaxation", "scaling.relaxation", 0.0, 1.0, true);
  if (in.has(sp, "variance_floor"))
    o.varianceFloor = in.number(sp, "variance_floor", "scaling.variance_floor", 0.0, 1.0);
  if (in.has(sp, "open_loop_samples"))
    s.openLoopScalingSamples =
        in.integer(sp, "open_loop_samples", "scaling.open_loop_samples", 100, 1000000);
  if (paper) applyPaperScaling(s);
  if (o.sampling == montecarlo::GermSampling::ScrambledSobol) {
    // Each randomization is a whole Sobol' net: samples / randomizations rounds up to a power
    // of two (at least 16); the file records the count used.
    auto whole = [&](long samples) {
      long m = 16;
      while (m * o.randomizations < samples) m *= 2;
      return m * o.randomizations;
    };
    o.samples = whole(o.samples);
    if (s.openLoopScalingSamples > 0) s.openLoopScalingSamples = whole(s.openLoopScalingSamples);
  }
}

// Where the parser is in the document: the path of keys and array indices of the value being
// read (e.g. "obstacles[1].center[0]"), for the messages of a key given twice (nlohmann keeps
// the last one silently) and of a number beyond double (the parser names only its text).
class ParsePosition {
 public:
  explicit ParsePosition(std::string origin) : origin_(std::move(origin)) {}

  std::string path() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.array)
        out += "[" + std::to_string(f.elements) + "]";
      else if (!f.key.empty())
        out += (out.empty() ? "" : ".") + excerpt(f.key);
    }
    return out;
  }

  // The parser callback's work: refuses a key given twice in one object.
  void onEvent(json::parse_event_t event, const json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        frames_.push_back({event == json::parse_event_t::array_start, {}, {}, 0});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        endOfValue();
        break;
      case json::parse_event_t::key:
        if (!frames_.empty()) {
          Frame& f = frames_.back();
          f.key = parsed.get<std::string>();
          if (!f.keys.insert(f.key).second)
            throw UsageError(origin_ + ": field '" + path() + "' is given twice");
        }
        break;
      case json::parse_event_t::value:
        endOfValue();
        break;
    }
  }

 private:
  struct Frame {
    bool array;
    std::set<std::string> keys;  // an object's keys so far
    std::string key;             // an object's current key
    long elements;               // an array's complete elements so far: the current one's index
  };
  void endOfValue() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().elements;
  }

  std::string origin_;
  std::vector<Frame> frames_;
};

// The text of the number nlohmann's overflow message quotes ("number overflow parsing '1e400'").
std::string overflowingNumber(const std::string& message) {
  const std::string marker = "parsing '";
  const auto from = message.find(marker);
  if (from == std::string::npos) return "";
  const auto begin = from + marker.size(), to = message.find('\'', begin);
  return message.substr(begin, to == std::string::npos ? std::string::npos : to - begin);
}

// A NUL byte ends nlohmann's input silently (what follows it was ignored): a scenario file is
// text, so any NUL is refused, by its line and column.
void refuseNulBytes(const std::string& text, const std::string& origin) {
  const auto at = text.find('\0');
  if (at == std::string::npos) return;
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
  const auto lineStart = text.rfind('\n', at);
  const auto column = at - (lineStart == std::string::npos ? 0 : lineStart + 1) + 1;
  throw UsageError(origin + ": not valid JSON (a NUL byte at line " + std::to_string(line) +
                   ", column " + std::to_string(column) + ": a scenario file is text)");
}

json parseJson(const std::string& text, const std::string& origin) {
  refuseNulBytes(text, origin);
  auto position = std::make_shared<ParsePosition>(origin);
  try {
    return json::parse(text, [position](int, json::parse_event_t event, json& parsed) {
      position->onEvent(event, parsed);
      return true;
    });
  } catch (const json::out_of_range& e) {
    // A number beyond double (e.g. 1e400: JSON has no inf), by the field it was given for.
    if (e.id == 406)
      throw UsageError(origin + ": field '" + position->path() +
                       "' = " + excerpt(overflowingNumber(e.what())) +
                       " is beyond the range of double (|x| < 1.8e308)");
    throw UsageError(origin + ": not valid JSON (" + excerpt(e.what(), 200) + ")");
  } catch (const json::exception& e) {
    throw UsageError(origin + ": not valid JSON (" + excerpt(e.what(), 200) + ")");
  }
}

}  // namespace

Scenario parseScenario(const std::string& textIn, const std::string& expectedModel,
                       const std::string& origin) {
  const json root = parseJson(textIn, origin);
  Reader in(origin);
  if (!root.is_object()) in.fail("(root)", "must be a JSON object");
  // "layout": the stress-suite generator's provenance record (seed, index, guide length), read
  // by no one.
  in.onlyKeys(root, "",
              {"model",
               "dt",
               "N",
               "H",
               "order",
               "quadrature_points",
               "quadrature",
               "p",
               "x0",
               "x_goal",
               "parameters",
               "initial_state_uncertainty",
               "obstacles",
               "state_bounds",
               "cost",
               "control_bounds",
               "initial_control",
               "safe_control",
               "guide",
               "solver",
               "scaling",
               "measurement_noise_std",
               "goal_tolerance",
               "realizations",
               "seed",
               "method_variant",
               "chance_constraint",
               "layout"});
  Scenario sc;
  apps::ExperimentSpec& s = sc.spec;
  s.modelName = in.text(root, "model", "model");
  if (!expectedModel.empty() && s.modelName != expectedModel)
    in.fail("model", "is " + inQuotes(s.modelName) + ": this program runs '" + expectedModel + "'");
  s.dt = in.number(root, "dt", "dt", 0.0, 1.0, true);
  s.horizon = in.integer(root, "N", "N", 1, 100000);
  s.predictionHorizon = in.integer(root, "H", "H", 1, s.horizon);
  s.degree = in.integer(root, "order", "order", 0, 6);
  s.probability = in.number(root, "p", "p", 0.0, 1.0, true, true);

  const ModelEntry* entry = findModel(s.modelName);
  if (entry == nullptr) {
    std::string allowed;
    for (const std::string& name : registeredModelNames())
      allowed += (allowed.empty() ? "" : ", ") + name;
    in.fail("model", inQuotes(s.modelName) + " is unknown: allowed " + allowed);
  }
  std::shared_ptr<const ddp::ParametricModel> model;
  try {
    model = entry->make(s.dt);
  } catch (const std::invalid_argument& e) {
    in.fail("dt", std::string("is refused by the model: ") + e.what());
  }
  if (!model) in.fail("model", "'" + s.modelName + "': its factory returned no model");
  // The names and units go into the file beside the data: one per entry, as the model declares.
  const auto declared = [&](const char* what, std::size_t count, int size) {
    if (static_cast<int>(count) != size)
      in.fail("model", "'" + s.modelName + "' declares " + std::to_string(count) + " " + what +
                           " for " + std::to_string(size));
  };
  declared("state names", model->stateNames().size(), model->stateSize());
  declared("state units", model->stateUnits().size(), model->stateSize());
  declared("control names", model->controlNames().size(), model->controlSize());
  declared("control units", model->controlUnits().size(), model->controlSize());
  declared("parameter names", model->parameterNames().size(), model->parameterSize());
  declared("parameter units", model->parameterUnits().size(), model->parameterSize());
  for (int a : entry->positions)
    if (a >= model->stateSize())
      in.fail("model", "'" + s.modelName + "': position index " + std::to_string(a) +
                           " is not below the state size " + std::to_string(model->stateSize()));
  s.positions = entry->positions;
  s.model = model;
  const int n = model->stateSize();

  parseParameters(in, root, *model, s);
  // States beyond 10^6 (metres, radians, m/s) are no experiment: their squares in the
  // covariances would approach the overflow of double.
  s.x0 = in.vector(root, "x0", "x0", n, -kMaxState, kMaxState);
  s.goal = in.vector(root, "x_goal", "x_goal", n, -kMaxState, kMaxState);

  parseObstacles(in, root, s);
  parseStateBounds(in, root, *model, s);
  parseCostAndControls(in, root, s);
  parseSolver(in, root, s);
  parseChanceConstraint(in, root, s);
  const bool paper = parseMethodVariant(in, root, s);
  if (paper) applyPaperSolver(s);
  checkAgainstMargins(in, s);
  parseScaling(in, root, s, paper);
  if (paper) applyPaperScaling(s);  // also without a scaling section
  s.measurementNoiseStd =
      in.has(root, "measurement_noise_std")
          ? in.vector(root, "measurement_noise_std", "measurement_noise_std", n, 0.0, kMaxState)
          : Eigen::VectorXd::Zero(n);
  // The paper variant: its section is read and checked, no path planned.
  parseGuide(in, root, s, !paper);
  requireReachableWithinHorizon(in, s);
  if (in.has(root, "goal_tolerance"))
    s.goalTolerance = in.number(root, "goal_tolerance", "goal_tolerance", 0.0, 1e6, true);
  if (in.has(root, "realizations"))
    sc.realizations = in.integer(root, "realizations", "realizations", 1, 100000000);
  if (in.has(root, "seed"))
    sc.seed = static_cast<std::uint64_t>(
        in.integer64(root, "seed", "seed", 0, std::numeric_limits<long long>::max()));
  return sc;
}

Scenario readScenario(const std::filesystem::path& path, const std::string& expectedModel) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (std::filesystem::is_directory(status))
    throw UsageError("--config '" + path.string() + "' is a directory, not a scenario file");
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw UsageError("--config '" + path.string() +
                     "' is not a regular file (a device or a FIFO is not read)");
  // Scenario files are a few kilobytes; a larger one is a wrong file.
  constexpr std::uintmax_t kMaxBytes = 16u << 20;
  if (std::filesystem::exists(status) && std::filesystem::file_size(path, error) > kMaxBytes)
    throw UsageError("--config '" + path.string() + "' is larger than 16 MiB: not a scenario file");
  std::ifstream file(path);
  if (!file) throw UsageError("--config '" + path.string() + "' cannot be read");
  std::stringstream buffer;
  buffer << file.rdbuf();
  if (file.bad()) throw UsageError("--config '" + path.string() + "' cannot be read");
  Scenario s = parseScenario(buffer.str(), expectedModel, path.string());
  s.source = path;
  return s;
}

namespace {
json array(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}
}  // namespace

const char* germSamplingName(montecarlo::GermSampling sampling) {
  return sampling == montecarlo::GermSampling::ScrambledSobol ? "sobol" : "random";
}

const char* scalingSourceName(apps::ScalingSource source) {
  return source == apps::ScalingSource::MonteCarlo ? "monte_carlo" : "gaussian";
}

// A distribution's defining numbers under the keys the reader takes.
json distributionJson(const uq::RandomVariable& v) {
  json p{{"distribution", v.distributionName()}};
  const std::vector<double>& d = v.definition();
  switch (v.distribution()) {
    case uq::Distribution::Normal:
      p["mean"] = v.parameterA();
      p["std"] = v.parameterB();
      break;
    case uq::Distribution::Uniform:
      p["low"] = v.parameterA();
      p["high"] = v.parameterB();
      break;
    case uq::Distribution::Beta:
      p["a"] = v.shapeA();
      p["b"] = v.shapeB();
      p["low"] = v.parameterA();
      p["high"] = v.parameterB();
      break;
    case uq::Distribution::Gamma:
      p["shape"] = v.parameterA();
      p["scale"] = v.parameterB();
      break;
    case uq::Distribution::Lognormal:
      p["mu"] = d[0];
      p["sigma"] = d[1];
      break;
    case uq::Distribution::TruncatedNormal:
      p["mean"] = d[0];
      p["std"] = d[1];
      p["low"] = d[2];
      p["high"] = d[3];
      break;
    case uq::Distribution::Triangular:
      p["low"] = d[0];
      p["mode"] = d[1];
      p["high"] = d[2];
      break;
    case uq::Distribution::Weibull:
      p["shape"] = d[0];
      p["scale"] = d[1];
      break;
    case uq::Distribution::Empirical:
      p["samples"] = d;
      break;
  }
  return p;
}

std::string resolvedScenarioJson(const Scenario& sc) {
  const apps::ExperimentSpec& s = sc.spec;
  const auto paramNames = s.model->parameterNames();
  const auto stateNames = s.model->stateNames();
  json j;
  j["model"] = s.modelName;
  j["dt"] = s.dt;
  j["N"] = s.horizon;
  j["H"] = s.predictionHorizon;
  j["order"] = s.degree;
  if (s.quadratureRule == ddp::QuadratureKind::Smolyak) {
    j["quadrature"] = {{"rule", "smolyak"},
                       {"level", s.sparseLevel},
                       {"sequence", kSequenceNames[static_cast<std::size_t>(s.sparseSequence)]}};
  } else {
    j["quadrature"] = {{"rule", "tensor"}};
    j["quadrature_points"] = s.quadraturePoints.empty() ? ddp::GpcSettings::kDefaultQuadraturePoints
                                                        : s.quadraturePoints.front();
  }
  j["p"] = s.probability;
  j["x0"] = array(s.x0);
  j["x_goal"] = array(s.goal);
  json params = json::array();
  for (std::size_t i = 0; i < s.parameters.size(); ++i) {
    const uq::RandomVariable& v = s.parameters[i];
    json p = distributionJson(v);
    p["name"] = paramNames[i];
    params.push_back(p);
  }
  j["parameters"] = params;
  json initial = json::array();
  for (const ddp::UncertainInitialState& x : s.initialStates) {
    json o = distributionJson(x.variable);
    o["state"] = stateNames[static_cast<std::size_t>(x.stateIndex)];
    initial.push_back(o);
  }
  j["initial_state_uncertainty"] = initial;
  json obstacles = json::array();
  for (const auto& o : s.obstacles)
    obstacles.push_back({{"center", array(o.center)}, {"radius", o.radius}});
  j["obstacles"] = obstacles;
  json bounds = json::array();
  for (const auto& b : s.stateBounds)
    bounds.push_back({{"state", stateNames[static_cast<std::size_t>(b.state)]},
                      {"lower", b.lower},
                      {"upper", b.upper}});
  j["state_bounds"] = bounds;
  j["cost"] = {{"state_weight", array(s.stateWeight.diagonal())},
               {"terminal_weight", array(s.terminalWeight.diagonal())},
               {"control_weight", array(s.controlWeight.diagonal())},
               {"control_reference",
                array(s.controlReference.size() > 0
                          ? s.controlReference
                          : Eigen::VectorXd(Eigen::VectorXd::Zero(s.model->controlSize())))}};
  j["control_bounds"] = {{"lower", array(s.controlLower)}, {"upper", array(s.controlUpper)}};
  j["initial_control"] = array(s.initialControl);
  j["safe_control"] = array(s.safeControl);
  const std::vector<std::string> guided = s.guidedMethods();
  j["guide"] = {{"enabled", !guided.empty()},
                {"clearance", s.guideSettings.clearance},
                {"resolution", s.guideSettings.resolution},
                {"lookahead", s.guideSettings.lookahead}};
  if (!guided.empty()) j["guide"]["methods"] = guided;
  j["solver"] = {{"open_loop_max_iterations", s.openLoopSolver.maxIterations},
                 {"mpc_max_iterations", s.mpcSolver.maxIterations},
                 {"mpc_first_max_iterations", s.mpcFirstMaxIterations},
                 {"stationarity_tolerance", s.openLoopSolver.stationarityTolerance},
                 {"mpc_stationarity_tolerance", s.mpcSolver.stationarityTolerance},
                 {"mpc_warm_start_multipliers", s.mpcWarmStartMultipliers},
                 {"mpc_warm_start_penalties", s.mpcWarmStartPenalties},
                 {"mpc_keep_feasibility", s.mpcSolver.keepFeasibility},
                 {"open_loop_refresh_s", s.openLoopSolver.refreshConstants ==
                                                 ddp::SolverOptions::ConstantsRefresh::EveryStep
                                             ? "every_step"
                                             : "every_subproblem"},
                 {"mpc_refresh_s_every_step",
                  s.mpcSolver.refreshConstants == ddp::SolverOptions::ConstantsRefresh::EveryStep},
                 {"constraint_tolerance", s.openLoopSolver.constraintTolerance},
                 {"mpc_constraint_tolerance", s.mpcSolver.constraintTolerance},
                 {"mpc_constraint_margin", s.mpcConstraintMargin},
                 {"mpc_max_wall_time", s.mpcSolver.maxWallTime},
                 {"mpc_plan_before_start", s.mpcPlanBeforeStart},
                 {"back_off", s.backOff},
                 {"mpc_anytime", s.mpcAnytime},
                 {"mpc_plan_selection", s.mpcSelectPlans},
                 {"mpc_restart", s.mpcRestart},
                 {"baseline_plan_selection", s.baselineSelectPlans},
                 {"penalty_init", s.openLoopSolver.penaltyInit}};
  j["chance_constraint"] = {
      {"form", s.obstacleForm == ddp::ObstacleForm::Distance ? "distance" : "squared"},
      {"bound_order", s.lambdaBoundOrder}};
  j["method_variant"] = s.methodVariant;
  const montecarlo::MonteCarloScalingOptions& so = s.scalingOptions;
  j["scaling"] = {{"source", scalingSourceName(s.scaling)},
                  {"sampling", germSamplingName(so.sampling)},
                  {"samples", so.samples},
                  {"randomizations", so.randomizations},
                  {"reuse_tolerance", so.reuseTolerance},
                  {"variance_floor", so.varianceFloor},
                  {"relaxation", s.scalingRelaxation},
                  {"open_loop_samples", s.openLoopSamples()}};
  j["measurement_noise_std"] =
      array(s.measurementNoiseStd.size() > 0
                ? s.measurementNoiseStd
                : Eigen::VectorXd(Eigen::VectorXd::Zero(s.model->stateSize())));
  j["goal_tolerance"] = s.goalTolerance;
  j["realizations"] = sc.realizations;
  j["seed"] = sc.seed;
  return j.dump(2);
}

}  // namespace gpcddp::apps
