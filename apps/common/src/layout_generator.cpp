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
  if (!(s.minObstacles >= 1 && s.minObstacles <= s.maxObstacles && s.maxObstacles <= 50))
    throw std::invalid_argument("layout: obstacle counts must satisfy 1 <= min <= max <= 50");
  if (!(s.minRadius > 0.0 && s.minRadius <= s.maxRadius))
    throw std::invalid_argument("layout: radii must satisfy 0 < min <= max");
  if (!(s.margin >= 0.0) || !(s.nominalSpeed > 0.0) || s.maxDraws < 1)
    throw std::invalid_argument("layout: margin >= 0, nominal speed > 0, max draws >= 1");
}

}  // namespace

json generateLayout(const json& templateScenario, std::uint64_t seed, int index,
                    const LayoutSettings& settings) {
  checkSettings(settings);
  if (index < 0) throw std::invalid_argument("layout: index must be >= 0");
  montecarlo::RandomStream stream(seed, static_cast<std::uint64_t>(index),
                                  montecarlo::StreamPurpose::Layouts);
  auto uniform = [&](double lo, double hi) {
    return boost::random::uniform_real_distribution<double>(lo, hi)(stream);
  };
  const double dt = templateScenario.at("dt").get<double>();
  const int H = templateScenario.at("H").get<int>();
  const Vector2d start(0.0, 0.0);
  for (int draw = 0; draw < settings.maxDraws; ++draw) {
    const double direction = uniform(0.0, 2.0 * std::numbers::pi);
    const double distance = uniform(settings.minGoalDistance, settings.maxGoalDistance);
    const Vector2d goal = distance * Vector2d(std::cos(direction), std::sin(direction));
    const int count = boost::random::uniform_int_distribution<int>(settings.minObstacles,
                                                                   settings.maxObstacles)(stream);
    std::vector<ddp::BallObstacle> obstacles;
    // The first across the straight line: its centre within half a radius of it.
    const Vector2d along = (goal - start) / distance, normal(-along.y(), along.x());
    const double r0 = uniform(settings.minRadius, settings.maxRadius);
    obstacles.push_back(
        {VectorXd(start + uniform(0.35, 0.65) * (goal - start) + uniform(-0.5, 0.5) * r0 * normal),
         r0});
    const Vector2d lo = start.cwiseMin(goal).array() - 1.0, hi = start.cwiseMax(goal).array() + 1.0;
    for (int o = 1; o < count; ++o) {
      const double r = uniform(settings.minRadius, settings.maxRadius);
      obstacles.push_back(
          {VectorXd(Vector2d(uniform(lo.x(), hi.x()), uniform(lo.y(), hi.y()))), r});
    }
    // Start and goal keep the margin; a guide path keeps it everywhere.
    bool clear = true;
    for (const auto& o : obstacles)
      clear &= (start - o.center).norm() > o.radius + settings.margin &&
               (goal - o.center).norm() > o.radius + settings.margin;
    if (!clear) continue;
    mpc::GuidePathSettings guide;
    guide.clearance = settings.margin;
    const auto path = mpc::GuidePath::plan(start, goal, obstacles, guide);
    if (!path || path->clearanceFrom(obstacles) < settings.margin - 1e-9) continue;

    json out = templateScenario;
    const int N =
        std::max(H, static_cast<int>(std::ceil(path->length() / (settings.nominalSpeed * dt))));
    out["N"] = N;
    out["x0"] = {start.x(), start.y(), 0.0};
    out["x_goal"] = {goal.x(), goal.y(), 0.0};
    out["obstacles"] = json::array();
    for (const auto& o : obstacles)
      out["obstacles"].push_back({{"center", {o.center[0], o.center[1]}}, {"radius", o.radius}});
    const bool normalParameters = uniform(0.0, 1.0) < 0.5;
    json parameters = json::array();
    for (const auto& p : templateScenario.at("parameters")) {
      json q = {{"name", p.at("name")}};
      if (normalParameters) {
        q["distribution"] = "normal";
        q["mean"] = kParameterMean;
        q["variance"] = kParameterVariance;
      } else {
        q["distribution"] = "uniform";
        q["mean"] = kParameterMean;
        q["delta"] = std::sqrt(3.0 * kParameterVariance);  // the same variance
      }
      parameters.push_back(q);
    }
    out["parameters"] = parameters;
    out["guide"] = {{"enabled", true}, {"clearance", settings.margin}};
    out["layout"] = {{"seed", seed}, {"index", index}, {"path_length", path->length()}};
    return out;
  }
  throw std::runtime_error("layout " + std::to_string(index) + ": no layout with a path keeping " +
                           std::to_string(settings.margin) + " m in " +
                           std::to_string(settings.maxDraws) + " draws");
}

}  // namespace gpcddp::apps
