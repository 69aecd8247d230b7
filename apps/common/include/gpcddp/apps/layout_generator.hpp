#pragma once
// Seeded random layouts of the wheeled-robot scenario for stress tests, made as a user edits the
// shipped scenario: only the goal, the obstacles and the parameters' distribution change; N, H,
// the solver settings and the guide stay the template's (data/wheeled_robot.json), nothing is
// stretched or switched on for the suite. The start is the origin facing +x; the goal lies in
// any direction (behind the start too) at 3-4 m; across the straight line to it stands either
// one obstacle or a pair whose gap is narrower than the chance margin (the way is around the
// pair, not through it); 0-2 more stand beside the line. The parameters are normal (the
// paper's) or uniform with the same mean and variance.
//
// A layout is kept when the start and the goal keep `margin` from every obstacle and a path
// around them keeps it too (mpc::GuidePath::plan); otherwise it is drawn again. Layout i of seed
// S is the first accepted draw of the stream (S, i, Layouts): the same layouts for any number
// of layouts asked for, any thread count and any machine.

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "gpcddp/ddp/gpc/chance_constraint.hpp"

namespace gpcddp::apps {

struct LayoutSettings {
  double minGoalDistance = 3.0, maxGoalDistance = 4.0;  ///< [m] from the start
  double minRadius = 0.25, maxRadius = 0.4;             ///< [m] of the obstacles across the line
  int maxBeside = 2;                                    ///< obstacles beside the line: 0..maxBeside
  double pairShare = 0.5;   ///< the share of layouts with a pair across the line
  double maxPairGap = 0.3;  ///< [m] the pair's gap lies in [0, maxPairGap]
  double margin = 0.2;      ///< [m] kept by start, goal and a path around the obstacles
  int maxDraws = 10000;     ///< per layout, before giving up (std::runtime_error)
};

/// A drawn layout is kept when start and goal keep `margin` from every obstacle's surface and a
/// guide path planned with that clearance on a grid of `resolution` exists and keeps at least
/// `pathClearance` (shared by the robot's and the quadrotor's generators).
bool layoutKeepsMargin(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                       const std::vector<ddp::BallObstacle>& obstacles, double margin,
                       double resolution, double pathClearance);

/// Layout `index` of `seed` as a complete scenario (the template with x0, x_goal, obstacles and
/// parameters replaced; "layout" holds {"seed", "index", "kind"}, kind "single" or "pair").
/// Throws std::invalid_argument on settings out of range, std::runtime_error when no layout
/// passes the check within maxDraws.
nlohmann::json generateLayout(const nlohmann::json& templateScenario, std::uint64_t seed, int index,
                              const LayoutSettings& settings = {});

}  // namespace gpcddp::apps
