// The guide path against the exact shortest path around a disc (two tangents and an arc), its
// clearance, projection and visibility, 3-D, and the case without a path.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gpcddp/mpc/guide_path.hpp"

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;
using gpcddp::ddp::BallObstacle;
using gpcddp::mpc::GuidePath;
using gpcddp::mpc::GuidePathSettings;

namespace {

// Shortest path from (-d, 0) to (d, 0) around a disc of radius rho at the origin: the two
// tangents and the arc between their contact points.
double tangentArcLength(double d, double rho) {
  const double tangent = std::sqrt(d * d - rho * rho);
  const double alpha = std::acos(rho / d);
  return 2.0 * tangent + rho * (std::numbers::pi - 2.0 * alpha);
}

}  // namespace

TEST(GuidePath, ShortestPathAroundADiscMatchesTangentsAndArc) {
  const std::vector<BallObstacle> disc = {{Vector2d(0.0, 0.0), 0.5}};
  GuidePathSettings settings;
  settings.clearance = 0.2;
  settings.resolution = 0.02;
  const auto path = GuidePath::plan(Vector2d(-2.0, 0.0), Vector2d(2.0, 0.0), disc, settings);
  ASSERT_TRUE(path.has_value());
  const double exact = tangentArcLength(2.0, 0.7);
  // The polyline cuts the arc's chords at the grid's resolution: a little longer than exact.
  EXPECT_GT(path->length(), exact - 1e-9);
  EXPECT_LT(path->length(), exact * 1.02);
  EXPECT_GE(path->clearanceFrom(disc), 0.2 - 1e-9);
  EXPECT_LT(path->clearanceFrom(disc), 0.2 + 2 * settings.resolution);
  EXPECT_EQ(path->pointAt(0.0), Vector2d(-2.0, 0.0));
  EXPECT_EQ(path->pointAt(path->length() + 1.0), Vector2d(2.0, 0.0));
}

TEST(GuidePath, FreeStraightLineIsKeptAsOneSegment) {
  const std::vector<BallObstacle> aside = {{Vector2d(0.0, 2.0), 0.5}};
  const auto path = GuidePath::plan(Vector2d(0.0, 0.0), Vector2d(3.0, 0.0), aside);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->waypoints().cols(), 2);
  EXPECT_NEAR(path->length(), 3.0, 1e-12);
}

TEST(GuidePath, ProjectionNeverGoesBackAndVisibilityTurnsTheCorner) {
  const std::vector<BallObstacle> disc = {{Vector2d(0.0, 0.0), 0.5}};
  const auto path = GuidePath::plan(Vector2d(-2.0, 0.0), Vector2d(2.0, 0.0), disc);
  ASSERT_TRUE(path.has_value());
  const double half = path->length() / 2;
  const VectorXd mid = path->pointAt(half);
  EXPECT_NEAR(path->project(mid, 0.0), half, 1e-9);
  // From further along, the start's neighbourhood is not reachable again.
  EXPECT_GE(path->project(Vector2d(-2.0, 0.0), half), half);
  // From the start the goal is hidden behind the disc: with the path's own clearance the target
  // stops at the first tangent point, before the arc's middle; from the arc's middle (the top)
  // the goal is in sight.
  const double fromStart = path->visibleAhead(Vector2d(-2.0, 0.0), 0.0, disc, 0.15, 0.01);
  EXPECT_GT(fromStart, 0.0);
  EXPECT_LT(fromStart, half);
  const VectorXd top = path->pointAt(half);
  EXPECT_NEAR(path->visibleAhead(top, half, disc, 0.05, 0.01), path->length(), 1e-9);
  // Where the straight line is free, the target is the goal itself.
  const std::vector<BallObstacle> none;
  EXPECT_NEAR(path->visibleAhead(Vector2d(-2.0, 0.0), 0.0, none, 0.05, 0.01), path->length(), 1e-9);
  // A lookahead bounds the target: from the top, 0.7 m ahead instead of the goal; from the start,
  // the first tangent point is nearer than 2 m, so the bound changes nothing there (up to the
  // search step, whose grid starts at the bound).
  EXPECT_NEAR(path->visibleAhead(top, half, disc, 0.05, 0.01, 0.7), half + 0.7, 1e-9);
  EXPECT_NEAR(path->visibleAhead(Vector2d(-2.0, 0.0), 0.0, disc, 0.15, 0.01, 2.0), fromStart, 0.01);
}

TEST(GuidePath, ThreeDimensionsAroundASphere) {
  const std::vector<BallObstacle> sphere = {{Vector3d(0.0, 0.0, 0.0), 0.5}};
  GuidePathSettings settings;
  settings.clearance = 0.2;
  settings.resolution = 0.05;
  const auto path =
      GuidePath::plan(Vector3d(-2.0, 0.0, 0.0), Vector3d(2.0, 0.0, 0.0), sphere, settings);
  ASSERT_TRUE(path.has_value());
  // Any great circle through the poles is a shortest path: the same length as in 2-D (the
  // coarser 3-D grid leaves a few per cent).
  EXPECT_GT(path->length(), tangentArcLength(2.0, 0.7) - 1e-9);
  EXPECT_LT(path->length(), tangentArcLength(2.0, 0.7) * 1.05);
  EXPECT_GE(path->clearanceFrom(sphere), 0.2 - 1e-9);
}

TEST(GuidePath, NoPathWhenTheGoalIsWalledIn) {
  // A ring of 8 discs (radius 0.3) around the goal: gaps of 2 sin(pi / 8) - 0.6 = 0.165 m,
  // narrower than twice the clearance (0.15 m; the planner's tolerance is one cell, 0.05 m).
  std::vector<BallObstacle> ring;
  for (int i = 0; i < 8; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 8;
    ring.push_back({Vector2d(3.0 + std::cos(a), std::sin(a)), 0.3});
  }
  GuidePathSettings settings;
  settings.clearance = 0.15;
  EXPECT_FALSE(GuidePath::plan(Vector2d(0.0, 0.0), Vector2d(3.0, 0.0), ring, settings).has_value());
  settings.clearance = 0.0;  // the gaps are open without clearance
  EXPECT_TRUE(GuidePath::plan(Vector2d(0.0, 0.0), Vector2d(3.0, 0.0), ring, settings).has_value());
}

TEST(GuidePath, RejectsBadInput) {
  EXPECT_THROW(GuidePath::plan(Vector2d(0, 0), Vector3d(1, 1, 1), {}), std::invalid_argument);
  GuidePathSettings fine;
  fine.resolution = 1e-4;
  EXPECT_THROW(GuidePath::plan(Vector2d(0, 0), Vector2d(100, 100), {}, fine),
               std::invalid_argument);
  EXPECT_THROW(GuidePath(Eigen::MatrixXd(2, 0)), std::invalid_argument);
}

TEST(GuidePath, CoarseGridsNeverCutIntoAnObstacle) {
  // Cells as large as the obstacles: a path, when one is returned, keeps at least half the
  // clearance from every obstacle, whatever the grid's offset against them.
  const std::vector<BallObstacle> discs = {{Vector2d(0.0, 0.0), 0.5}, {Vector2d(1.2, 0.9), 0.4}};
  int planned = 0;
  for (double resolution : {0.3, 0.5, 0.7, 1.0})
    for (double offset : {0.0, 0.13, 0.29}) {
      GuidePathSettings settings;
      settings.clearance = 0.3;
      settings.resolution = resolution;
      const auto path = GuidePath::plan(Vector2d(-2.0 + offset, 0.1), Vector2d(2.5, 0.4 - offset),
                                        discs, settings);
      if (!path) continue;
      ++planned;
      EXPECT_GE(path->clearanceFrom(discs), 0.5 * settings.clearance - 1e-12)
          << "resolution " << resolution << " offset " << offset;
    }
  EXPECT_GT(planned, 0);
}
