#include "gpcddp/mpc/guide_path.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

namespace gpcddp::mpc {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Step costs inside an obstacle's clearance zone are multiplied by this: the path keeps the
// clearance wherever it can and enters the zone only where the start or the goal lies in it.
constexpr double kZonePenalty = 1000.0;

// Smallest distance from segment [a, b] to point c.
double segmentDistance(const VectorXd& a, const VectorXd& b, const VectorXd& c) {
  const VectorXd ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).norm();
}

// Smallest distance of segment [a, b] from the obstacles' surfaces.
double segmentClearance(const VectorXd& a, const VectorXd& b,
                        const std::vector<ddp::BallObstacle>& obstacles) {
  double worst = std::numeric_limits<double>::infinity();
  for (const auto& o : obstacles)
    worst = std::min(worst, segmentDistance(a, b, o.center) - o.radius);
  return worst;
}

double pointClearance(const VectorXd& p, const std::vector<ddp::BallObstacle>& obstacles) {
  double worst = std::numeric_limits<double>::infinity();
  for (const auto& o : obstacles) worst = std::min(worst, (p - o.center).norm() - o.radius);
  return worst;
}

}  // namespace

GuidePath::GuidePath(MatrixXd waypoints) : waypoints_(std::move(waypoints)) {
  if (waypoints_.cols() < 1 || waypoints_.rows() < 1)
    throw std::invalid_argument("GuidePath: needs at least one waypoint");
  arc_.assign(static_cast<std::size_t>(waypoints_.cols()), 0.0);
  for (Eigen::Index j = 1; j < waypoints_.cols(); ++j)
    arc_[static_cast<std::size_t>(j)] =
        arc_[static_cast<std::size_t>(j - 1)] + (waypoints_.col(j) - waypoints_.col(j - 1)).norm();
}

VectorXd GuidePath::pointAt(double s) const {
  if (waypoints_.cols() == 1 || s <= 0.0) return waypoints_.col(0);
  if (s >= length()) return waypoints_.col(waypoints_.cols() - 1);
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  const auto j = static_cast<Eigen::Index>(it - arc_.begin());  // arc_[j - 1] <= s < arc_[j]
  const double a = arc_[static_cast<std::size_t>(j - 1)], b = arc_[static_cast<std::size_t>(j)];
  const double t = b > a ? (s - a) / (b - a) : 0.0;
  return (1.0 - t) * waypoints_.col(j - 1) + t * waypoints_.col(j);
}

double GuidePath::project(const Eigen::Ref<const VectorXd>& z, double from) const {
  from = std::clamp(from, 0.0, length());
  double best = from, bestDistance = (pointAt(from) - z).norm();
  for (Eigen::Index j = 1; j < waypoints_.cols(); ++j) {
    const double a = arc_[static_cast<std::size_t>(j - 1)], b = arc_[static_cast<std::size_t>(j)];
    if (b <= from) continue;
    const VectorXd p = waypoints_.col(j - 1), q = waypoints_.col(j);
    const double len = b - a;
    double t = len > 0.0 ? std::clamp((z - p).dot(q - p) / (len * len), 0.0, 1.0) : 0.0;
    t = std::max(t, len > 0.0 ? (from - a) / len : 0.0);  // not behind `from`
    const double distance = (p + t * (q - p) - z).norm();
    if (distance < bestDistance) {
      bestDistance = distance;
      best = a + t * len;
    }
  }
  return best;
}

double GuidePath::visibleAhead(const Eigen::Ref<const VectorXd>& z, double from,
                               const std::vector<ddp::BallObstacle>& obstacles, double clearance,
                               double step, double lookahead) const {
  const VectorXd origin = z;
  const double required = std::min(clearance, pointClearance(origin, obstacles)) - 1e-9;
  const double end = lookahead > 0.0 ? std::min(length(), from + lookahead) : length();
  for (double s = end; s > from; s -= step)
    if (segmentClearance(origin, pointAt(s), obstacles) >= required) return s;
  return from;
}

double GuidePath::clearanceFrom(const std::vector<ddp::BallObstacle>& obstacles) const {
  double worst = pointClearance(waypoints_.col(0), obstacles);
  for (Eigen::Index j = 1; j < waypoints_.cols(); ++j)
    worst = std::min(worst, segmentClearance(waypoints_.col(j - 1), waypoints_.col(j), obstacles));
  return worst;
}

double GuidePath::gridCells(const VectorXd& start, const VectorXd& goal,
                            const std::vector<ddp::BallObstacle>& obstacles,
                            const GuidePathSettings& settings) {
  VectorXd lo = start.cwiseMin(goal), hi = start.cwiseMax(goal);
  for (const auto& o : obstacles) {
    lo = lo.cwiseMin((o.center.array() - o.radius).matrix());
    hi = hi.cwiseMax((o.center.array() + o.radius).matrix());
  }
  double cells = 1.0;
  for (Eigen::Index a = 0; a < start.size(); ++a)
    cells *= std::ceil((hi[a] - lo[a] + 2.0 * (settings.border + settings.clearance)) /
                       settings.resolution) +
             1.0;
  return cells;
}

std::optional<GuidePath> GuidePath::plan(const VectorXd& start, const VectorXd& goal,
                                         const std::vector<ddp::BallObstacle>& obstacles,
                                         const GuidePathSettings& settings) {
  const int dim = static_cast<int>(start.size());
  if (dim < 2 || dim > 3 || goal.size() != dim)
    throw std::invalid_argument("GuidePath::plan: start and goal need 2 or 3 coordinates");
  for (const auto& o : obstacles)
    if (o.center.size() != dim)
      throw std::invalid_argument("GuidePath::plan: obstacle centres need " + std::to_string(dim) +
                                  " coordinates");
  if (!(settings.resolution > 0.0) || !(settings.clearance >= 0.0) || !(settings.border >= 0.0))
    throw std::invalid_argument(
        "GuidePath::plan: resolution must be > 0, clearance and border >= 0");
  // The grid: cell centres lo + h * index over the padded bounding box.
  VectorXd lo = start.cwiseMin(goal), hi = start.cwiseMax(goal);
  for (const auto& o : obstacles) {
    lo = lo.cwiseMin((o.center.array() - o.radius).matrix());
    hi = hi.cwiseMax((o.center.array() + o.radius).matrix());
  }
  lo.array() -= settings.border + settings.clearance;
  hi.array() += settings.border + settings.clearance;
  const double h = settings.resolution;
  std::array<long, 3> size{1, 1, 1};
  long cells = 1;
  for (int a = 0; a < dim; ++a) {
    size[static_cast<std::size_t>(a)] = static_cast<long>(std::ceil((hi[a] - lo[a]) / h)) + 1;
    cells *= size[static_cast<std::size_t>(a)];
    if (cells > settings.maxCells)
      throw std::invalid_argument("GuidePath::plan: the grid would exceed " +
                                  std::to_string(settings.maxCells) +
                                  " cells: raise the resolution");
  }
  auto centre = [&](long index) {
    VectorXd p(dim);
    for (int a = 0; a < dim; ++a) {
      p[a] = lo[a] + h * static_cast<double>(index % size[static_cast<std::size_t>(a)]);
      index /= size[static_cast<std::size_t>(a)];
    }
    return p;
  };
  auto cellOf = [&](const VectorXd& p) {
    long index = 0, stride = 1;
    for (int a = 0; a < dim; ++a) {
      const long i = std::clamp(static_cast<long>(std::lround((p[a] - lo[a]) / h)), 0L,
                                size[static_cast<std::size_t>(a)] - 1);
      index += i * stride;
      stride *= size[static_cast<std::size_t>(a)];
    }
    return index;
  };
  // Cell weights: blocked inside an obstacle, penalized inside its clearance zone.
  std::vector<float> weight(static_cast<std::size_t>(cells), 1.0f);
  for (long c = 0; c < cells; ++c) {
    const double clearance = pointClearance(centre(c), obstacles);
    if (clearance < 0.0)
      weight[static_cast<std::size_t>(c)] = 0.0f;  // blocked
    else if (clearance < settings.clearance)
      weight[static_cast<std::size_t>(c)] = static_cast<float>(kZonePenalty);
  }
  const long from = cellOf(start), to = cellOf(goal);
  weight[static_cast<std::size_t>(from)] = weight[static_cast<std::size_t>(to)] = 1.0f;
  // Neighbour offsets (8- or 26-connected) with their lengths.
  std::vector<std::pair<std::array<int, 3>, double>> steps;
  for (int dz = dim == 3 ? -1 : 0; dz <= (dim == 3 ? 1 : 0); ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx != 0 || dy != 0 || dz != 0)
          steps.push_back({{dx, dy, dz}, h * std::sqrt(double(dx * dx + dy * dy + dz * dz))});
  std::vector<double> distance(static_cast<std::size_t>(cells),
                               std::numeric_limits<double>::infinity());
  std::vector<long> parent(static_cast<std::size_t>(cells), -1);
  using Entry = std::pair<double, long>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  distance[static_cast<std::size_t>(from)] = 0.0;
  queue.push({0.0, from});
  while (!queue.empty()) {
    const auto [d, c] = queue.top();
    queue.pop();
    if (d > distance[static_cast<std::size_t>(c)]) continue;
    if (c == to) break;
    std::array<long, 3> idx{c % size[0], (c / size[0]) % size[1], c / (size[0] * size[1])};
    for (const auto& [offset, length] : steps) {
      std::array<long, 3> next{};
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        next[static_cast<std::size_t>(a)] =
            idx[static_cast<std::size_t>(a)] + offset[static_cast<std::size_t>(a)];
        inside &= next[static_cast<std::size_t>(a)] >= 0 &&
                  next[static_cast<std::size_t>(a)] < size[static_cast<std::size_t>(a)];
      }
      if (!inside) continue;
      const long n = next[0] + size[0] * (next[1] + size[1] * next[2]);
      const float w = weight[static_cast<std::size_t>(n)];
      if (w == 0.0f) continue;
      const double candidate = d + length * 0.5 * (w + weight[static_cast<std::size_t>(c)]);
      if (candidate < distance[static_cast<std::size_t>(n)]) {
        distance[static_cast<std::size_t>(n)] = candidate;
        parent[static_cast<std::size_t>(n)] = c;
        queue.push({candidate, n});
      }
    }
  }
  if (!std::isfinite(distance[static_cast<std::size_t>(to)])) return std::nullopt;
  // The grid path from start to goal, with the exact start and goal at its ends.
  std::vector<VectorXd> points{goal};
  for (long c = parent[static_cast<std::size_t>(to)]; c != -1 && c != from;
       c = parent[static_cast<std::size_t>(c)])
    points.push_back(centre(c));
  points.push_back(start);
  std::reverse(points.begin(), points.end());
  // Greedy shortening: a shortcut may not come closer to an obstacle than the grid path did
  // between its ends (nor than the clearance asked for).
  std::vector<double> local(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) local[i] = pointClearance(points[i], obstacles);
  std::vector<VectorXd> kept{points.front()};
  std::size_t i = 0;
  while (i + 1 < points.size()) {
    std::size_t best = i + 1;
    double floor = std::min(local[i], local[i + 1]);
    for (std::size_t j = i + 2; j < points.size(); ++j) {
      floor = std::min(floor, local[j]);
      const double required = std::min(settings.clearance, floor);
      if (segmentClearance(points[i], points[j], obstacles) >= required - 1e-12) best = j;
    }
    kept.push_back(points[best]);
    i = best;
  }
  MatrixXd waypoints(dim, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t j = 0; j < kept.size(); ++j)
    waypoints.col(static_cast<Eigen::Index>(j)) = kept[j];
  GuidePath path(std::move(waypoints));
  // The clearance holds wherever start and goal allow it (a path from a start inside the zone
  // leaves it from there); otherwise the obstacles leave no such path.
  const double required = std::min(
      {settings.clearance, pointClearance(start, obstacles), pointClearance(goal, obstacles)});
  // Between cell centres the grid path may dip into the zone by up to a cell, never by more
  // than half of it, and never into an obstacle.
  if (path.clearanceFrom(obstacles) < std::max(0.0, required - std::min(h, 0.5 * required)))
    return std::nullopt;
  return path;
}

Eigen::VectorXd GuidePath::aimFrom(const Eigen::Ref<const Eigen::VectorXd>& z, double& progress,
                                   const std::vector<ddp::BallObstacle>& obstacles,
                                   const GuidePathSettings& settings) const {
  progress = project(z, progress);
  const double ahead = visibleAhead(z, progress, obstacles, settings.clearance, settings.resolution,
                                    settings.lookahead);
  const Eigen::VectorXd carrot = pointAt(ahead);
  // The aim lies in the carrot's direction at the whole remaining way's distance (through the
  // carrot, then along the path): the quadratic cost then pulls as hard as the goal would at
  // that distance, instead of slowing down for the corner; where the goal is in sight it is the
  // goal itself. A lookahead bounds that distance as it bounds the carrot's.
  const double sight = (carrot - z).norm();
  double remaining = sight + length() - ahead;
  if (settings.lookahead > 0.0)
    remaining = std::min(remaining, std::max(sight, settings.lookahead));
  return sight > 1e-9 ? Eigen::VectorXd(z + (remaining / sight) * (carrot - z)) : carrot;
}

}  // namespace gpcddp::mpc
