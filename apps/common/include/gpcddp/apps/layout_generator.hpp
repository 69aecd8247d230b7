#pragma once
// Seeded random layouts of the wheeled-robot scenario for stress tests: the start at the origin
// facing +x, a goal in any direction, 3-6 circular obstacles of radius 0.2-0.5 m of which the
// first lies across the straight line from the start to the goal, and the uncertain parameters
// normal (the paper's) or uniform with the same mean and variance. A layout is kept only if a
// guide path keeps `margin` from every obstacle (GuidePath::plan, then its clearance checked);
// otherwise it is drawn again. The horizon N is the guide path's length at `nominalSpeed`; the
// guide is on. Everything else comes from a template scenario (data/wheeled_robot.json).
//
// Layout i of seed S is the first accepted draw of the stream (S, i, Layouts): the same layouts
// for any number of layouts asked for, any thread count and any machine.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace gpcddp::apps {

struct LayoutSettings {
  double minGoalDistance = 3.0, maxGoalDistance = 4.0;  ///< [m] from the start
  int minObstacles = 3, maxObstacles = 6;
  double minRadius = 0.2, maxRadius = 0.5;  ///< [m]
  double margin = 0.2;        ///< [m] clearance a guide path must keep (and start and goal)
  double nominalSpeed = 3.0;  ///< [m/s] along the guide path: N = length / (speed dt)
  int maxDraws = 10000;       ///< per layout, before giving up (std::runtime_error)
};

/// Layout `index` of `seed` as a complete scenario (the template with model, x0, x_goal, N,
/// obstacles, parameters and guide replaced; "layout" holds {"seed", "index", "path_length"}).
/// Throws std::invalid_argument on settings out of range, std::runtime_error when no layout
/// passes the check within maxDraws.
nlohmann::json generateLayout(const nlohmann::json& templateScenario, std::uint64_t seed, int index,
                              const LayoutSettings& settings = {});

}  // namespace gpcddp::apps
