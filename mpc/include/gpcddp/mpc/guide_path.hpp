#pragma once
// A guide path for the receding horizon: a collision-free polyline from the start to the goal
// around ball obstacles (2-D or 3-D), keeping a clearance, computed once before the loop. The
// receding-horizon cost tracks points along it instead of the goal, so that the short horizon is
// never pulled straight into an obstacle that lies between the start and the goal (a local
// minimum of goal tracking: the solve stops in front of the obstacle).
//
// Planning: shortest path on a grid (Dijkstra, 8- or 26-connected, cell size `resolution`) over
// the bounding box of start, goal and obstacles plus a border, cells blocked within
// radius + clearance of a centre; then shortened greedily: each waypoint is joined to the
// farthest later one whose segment keeps the clearance (exact segment-to-centre distances).
//
// Following: the progress along the path is the arc length of the closest path point to the
// current position, never decreasing; a cycle's target is the farthest path point that the
// current position sees with a clearance (the goal itself wherever the straight line to it is
// free), so that the receding horizon tracks the goal as before wherever it can, and turns the
// corners of the guide where an obstacle is in the way.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "gpcddp/ddp/gpc/chance_constraint.hpp"

namespace gpcddp::mpc {

struct GuidePathSettings {
  double clearance = 0.15;   ///< [m] kept from every obstacle's surface
  double resolution = 0.05;  ///< [m] grid cell size
  double border = 1.0;       ///< [m] around the bounding box of start, goal and obstacles
  long maxCells = 4000000;   ///< refuse grids larger than this (memory and time)
  /// [m] how far along the path ahead of the progress a cycle's target may lie; 0: as far as
  /// visible. A bound keeps the target from jumping ahead where a corner opens the view.
  double lookahead = 0.0;
};

class GuidePath {
 public:
  /// The shortest path with the clearance, or nullopt when none exists on the grid. Start and
  /// goal may lie within the clearance (not inside an obstacle): the path then keeps at least
  /// their own clearance. The path may undercut the clearance c by min(resolution, c / 2)
  /// between grid cells, never more, and never touches an obstacle. Throws std::invalid_argument on
  /// mismatched dimensions, a non-positive resolution or a grid above maxCells.
  static std::optional<GuidePath> plan(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                                       const std::vector<ddp::BallObstacle>& obstacles,
                                       const GuidePathSettings& settings = {});

  /// The cells of the grid plan() would search (its bounding box of start, goal and obstacles,
  /// padded by border + clearance, at the resolution), as a double (no overflow): plan() refuses
  /// more than maxCells.
  static double gridCells(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                          const std::vector<ddp::BallObstacle>& obstacles,
                          const GuidePathSettings& settings);

  /// A path through the given waypoints (dim x M, M >= 1).
  explicit GuidePath(Eigen::MatrixXd waypoints);

  int dimension() const { return static_cast<int>(waypoints_.rows()); }
  const Eigen::MatrixXd& waypoints() const { return waypoints_; }
  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }
  /// The point at arc length s (clamped to [0, length()]).
  Eigen::VectorXd pointAt(double s) const;
  /// Arc length of the point of the path closest to z, among the points at arc length >= from.
  double project(const Eigen::Ref<const Eigen::VectorXd>& z, double from) const;
  /// The largest arc length s in [from, from + lookahead] (searched backwards from its end in
  /// steps of `step`; lookahead 0: up to the path's end) whose point is visible from z: the
  /// segment from z to it keeps `clearance` from every obstacle, or as much as z itself has where
  /// z is closer than that. `from` when none is.
  double visibleAhead(const Eigen::Ref<const Eigen::VectorXd>& z, double from,
                      const std::vector<ddp::BallObstacle>& obstacles, double clearance,
                      double step, double lookahead = 0.0) const;
  /// Where a receding-horizon cycle at position z aims (a cycle's target position): advances
  /// `progress` (arc length, never decreasing) to z's projection, finds the farthest point z
  /// sees with settings.clearance (the carrot, visibleAhead in steps of settings.resolution up to
  /// settings.lookahead: a gap the path did not pass through is not looked through), and returns
  /// the point in the carrot's direction at the remaining way's length (to the carrot, then along
  /// the path; at most max(that sight, lookahead) with a lookahead): a first-order model of the
  /// squared path distance to the goal, so that a tracking cost pulls as the goal would at that
  /// distance. Where the goal is in sight that point is the goal.
  Eigen::VectorXd aimFrom(const Eigen::Ref<const Eigen::VectorXd>& z, double& progress,
                          const std::vector<ddp::BallObstacle>& obstacles,
                          const GuidePathSettings& settings) const;
  /// The smallest distance of the path from an obstacle's surface (negative: it enters one).
  double clearanceFrom(const std::vector<ddp::BallObstacle>& obstacles) const;

 private:
  Eigen::MatrixXd waypoints_;
  std::vector<double> arc_;  // cumulative arc length at each waypoint
};

}  // namespace gpcddp::mpc
