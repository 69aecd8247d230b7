#include "gpcddp/apps/quadrotor_layout_generator.hpp"

#include "gpcddp/apps/layout_generator.hpp"

#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpcddp/montecarlo/random_stream.hpp"
#include "gpcddp/mpc/guide_path.hpp"

namespace gpcddp::apps {
namespace {

using Eigen::Vector3d;
using nlohmann::json;

void checkSettings(const QuadrotorLayoutSettings& s) {
  if (!(s.maxShift >= 0.0) || !(s.maxResize >= 0.0))
    throw std::invalid_argument("quadrotor layout: shift and resize must be >= 0");
  if (!(s.minStartHeight <= s.maxStartHeight))
    throw std::invalid_argument("quadrotor layout: start heights must satisfy min <= max");
  if (!(s.margin >= 0.0) || s.maxDraws < 1)
    throw std::invalid_argument("quadrotor layout: margin >= 0, max draws >= 1");
}

Vector3d position(const json& state) {
  return Vector3d(state.at(0).get<double>(), state.at(1).get<double>(), state.at(2).get<double>());
}

}  // namespace

json generateQuadrotorLayout(const json& templateScenario, std::uint64_t seed, int index,
                             const QuadrotorLayoutSettings& settings) {
  checkSettings(settings);
  if (index < 0) throw std::invalid_argument("quadrotor layout: index must be >= 0");
  Vector3d start0, goal;
  std::vector<ddp::BallObstacle> spheres0;
  try {
    start0 = position(templateScenario.at("x0"));
    goal = position(templateScenario.at("x_goal"));
    for (const auto& o : templateScenario.at("obstacles"))
      spheres0.push_back({Eigen::VectorXd(position(o.at("center"))), o.at("radius").get<double>()});
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(
        "quadrotor layout: the template needs x0 and x_goal (3 positions first) and obstacles "
        "with a 3-D center and a radius each");
  }
  for (std::size_t o = 0; o < spheres0.size(); ++o)
    if (!(spheres0[o].radius > settings.maxResize))
      throw std::invalid_argument(
          "obstacles[" + std::to_string(o) + "].radius = " + std::to_string(spheres0[o].radius) +
          " m: the quadrotor's layouts resize each sphere by up to " +
          std::to_string(settings.maxResize) + " m, so its template's radii must exceed that");
  montecarlo::RandomStream stream(seed, static_cast<std::uint64_t>(index),
                                  montecarlo::StreamPurpose::Layouts);
  auto uniform = [&](double lo, double hi) {
    return boost::random::uniform_real_distribution<double>(lo, hi)(stream);
  };
  for (int draw = 0; draw < settings.maxDraws; ++draw) {
    const double angle = uniform(-std::numbers::pi, std::numbers::pi);
    // Rotation about the vertical axis through the goal.
    auto rotate = [&](const Vector3d& p) {
      const Vector3d d = p - goal;
      return Vector3d(goal.x() + std::cos(angle) * d.x() - std::sin(angle) * d.y(),
                      goal.y() + std::sin(angle) * d.x() + std::cos(angle) * d.y(), p.z());
    };
    Vector3d start = rotate(start0);
    start.z() = goal.z() + uniform(settings.minStartHeight, settings.maxStartHeight);
    std::vector<ddp::BallObstacle> spheres;
    for (const auto& s : spheres0) {
      Vector3d c = rotate(s.center);
      for (int a = 0; a < 3; ++a) c[a] += uniform(-settings.maxShift, settings.maxShift);
      spheres.push_back(
          {Eigen::VectorXd(c), s.radius + uniform(-settings.maxResize, settings.maxResize)});
    }
    if (!layoutKeepsMargin(start, goal, spheres, settings.margin, 0.1, 0.5 * settings.margin))
      continue;

    json out = templateScenario;
    for (int a = 0; a < 3; ++a) out["x0"][a] = start[a];
    out["obstacles"] = json::array();
    for (const auto& o : spheres)
      out["obstacles"].push_back(
          {{"center", {o.center[0], o.center[1], o.center[2]}}, {"radius", o.radius}});
    out["layout"] = {{"seed", seed}, {"index", index}, {"kind", "perturbed"}, {"rotation", angle}};
    return out;
  }
  throw std::runtime_error("quadrotor layout " + std::to_string(index) +
                           ": no layout with a path keeping " + std::to_string(settings.margin) +
                           " m in " + std::to_string(settings.maxDraws) + " draws");
}

}  // namespace gpcddp::apps
