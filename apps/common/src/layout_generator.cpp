#include "gpcddp/apps/layout_generator.hpp"

#include <boost/random/uniform_int_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "gpcddp/montecarlo/random_stream.hpp"
#include "gpcddp/mpc/guide_path.hpp"

namespace gpcddp::apps {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;
using nlohmann::json;

// The paper's parameter spread: normal with variance 1.5e-3, or uniform of the same variance.
constexpr double kParameterMean = 0.2, kParameterVariance = 1.5e-3;

void checkSettings(const LayoutSettings& s) {
  if (!(s.minGoalDistance > 0.0 && s.minGoalDistance <= s.maxGoalDistance))
    throw std::invalid_argument("layout: goal distances must satisfy 0 < min <= max");
  if (!(s.minRadius > 0.0 && s.minRadius <= s.maxRadius))
    throw std::invalid_argument("layout: radii must satisfy 0 < min <= max");
  if (s.maxBeside < 0 || s.maxBeside > 50)
    throw std::invalid_argument("layout: obstacles beside the line must be in 0..50");
  if (!(s.pairShare >= 0.0 && s.pairShare <= 1.0) || !(s.maxPairGap >= 0.0))
    throw std::invalid_argument("layout: pair share in [0, 1], pair gap >= 0");
  if (!(s.margin >= 0.0) || s.maxDraws < 1)
    throw std::invalid_argument("layout: margin >= 0, max draws >= 1");
}

// The template's parameters, normal (the paper's) or uniform of the same mean and variance.
json layoutParameters(const json& templateScenario, bool normal) {
  json parameters = json::array();
  for (const auto& p : templateScenario.at("parameters")) {
    json q = {{"name", p.at("name")}, {"mean", kParameterMean}};
    if (normal) {
      q["distribution"] = "normal";
      q["variance"] = kParameterVariance;
    } else {
      q["distribution"] = "uniform";
      q["delta"] = std::sqrt(3.0 * kParameterVariance);  // the same variance
    }
    parameters.push_back(q);
  }
  return parameters;
}

}  // namespace

bool layoutKeepsMargin(const VectorXd& start, const VectorXd& goal,
                       const std::vector<ddp::BallObstacle>& obstacles, double margin,
                       double resolution, double pathClearance) {
  for (const auto& o : obstacles)
    if (!((start - o.center).norm() > o.radius + margin &&
          (goal - o.center).norm() > o.radius + margin))
      return false;
  mpc::GuidePathSettings guide;
  guide.clearance = margin;
  guide.resolution = resolution;
  const auto path = mpc::GuidePath::plan(start, goal, obstacles, guide);
  return path && path->clearanceFrom(obstacles) >= pathClearance;
}

json generateLayout(const json& templateScenario, std::uint64_t seed, int index,
                    const LayoutSettings& settings) {
  checkSettings(settings);
  if (index < 0) throw std::invalid_argument("layout: index must be >= 0");
  montecarlo::RandomStream stream(seed, static_cast<std::uint64_t>(index),
                                  montecarlo::StreamPurpose::Layouts);
  auto uniform = [&](double lo, double hi) {
    return boost::random::uniform_real_distribution<double>(lo, hi)(stream);
  };
  const Vector2d start(0.0, 0.0);
  for (int draw = 0; draw < settings.maxDraws; ++draw) {
    const double direction = uniform(-std::numbers::pi, std::numbers::pi);
    const double distance = uniform(settings.minGoalDistance, settings.maxGoalDistance);
    const Vector2d goal = distance * Vector2d(std::cos(direction), std::sin(direction));
    const Vector2d along = (goal - start) / distance, normal(-along.y(), along.x());
    std::vector<ddp::BallObstacle> obstacles;
    const bool pair = uniform(0.0, 1.0) < settings.pairShare;
    const Vector2d across = start + uniform(0.35, 0.65) * (goal - start);
    const double r0 = uniform(settings.minRadius, settings.maxRadius);
    if (pair) {
      // Two discs on either side of the line, the gap between their surfaces off the line by
      // at most half the smaller radius.
      const double r1 = uniform(settings.minRadius, settings.maxRadius);
      const double gap = uniform(0.0, settings.maxPairGap);
      const double shift = uniform(-0.5, 0.5) * std::min(r0, r1);
      obstacles.push_back({VectorXd(across + (shift + 0.5 * gap + r0) * normal), r0});
      obstacles.push_back({VectorXd(across + (shift - 0.5 * gap - r1) * normal), r1});
    } else {
      // One disc, its centre within half a radius of the line.
      obstacles.push_back({VectorXd(across + uniform(-0.5, 0.5) * r0 * normal), r0});
    }
    const int beside = boost::random::uniform_int_distribution<int>(0, settings.maxBeside)(stream);
    for (int o = 0; o < beside; ++o) {
      const double r = uniform(settings.minRadius, settings.maxRadius);
      const double side = uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
      obstacles.push_back({VectorXd(start + uniform(0.15, 0.85) * (goal - start) +
                                    side * (r + uniform(0.3, 1.0)) * normal),
                           r});
    }
    if (!layoutKeepsMargin(start, goal, obstacles, settings.margin,
                           mpc::GuidePathSettings{}.resolution, settings.margin - 1e-9))
      continue;

    json out = templateScenario;
    out["x0"] = {start.x(), start.y(), 0.0};
    out["x_goal"] = {goal.x(), goal.y(), 0.0};
    out["obstacles"] = json::array();
    for (const auto& o : obstacles)
      out["obstacles"].push_back({{"center", {o.center[0], o.center[1]}}, {"radius", o.radius}});
    out["parameters"] = layoutParameters(templateScenario, uniform(0.0, 1.0) < 0.5);
    out["layout"] = {{"seed", seed}, {"index", index}, {"kind", pair ? "pair" : "single"}};
    return out;
  }
  throw std::runtime_error("layout " + std::to_string(index) + ": no layout with a path keeping " +
                           std::to_string(settings.margin) + " m in " +
                           std::to_string(settings.maxDraws) + " draws");
}

}  // namespace gpcddp::apps
