// The stress-suite layout generator: reproducible, every layout as its contract says (the
// template's N, solver and guide kept; one obstacle or a narrow pair across the straight line,
// radii and counts in range, start and goal keeping the margin, goals behind the start too), and
// a valid scenario.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/layout_generator.hpp"
#include "gpcddp/apps/scenario.hpp"

using namespace gpcddp;
using nlohmann::json;

namespace {

json robotTemplate() {
  std::ifstream in(std::string(GPCDDP_DATA_DIR) + "/wheeled_robot.json");
  return json::parse(in);
}

}  // namespace

TEST(LayoutGenerator, SameSeedSameLayoutsOthersDiffer) {
  const json t = robotTemplate();
  EXPECT_EQ(apps::generateLayout(t, 7, 3), apps::generateLayout(t, 7, 3));
  EXPECT_NE(apps::generateLayout(t, 7, 3)["obstacles"], apps::generateLayout(t, 7, 4)["obstacles"]);
  EXPECT_NE(apps::generateLayout(t, 7, 3)["obstacles"], apps::generateLayout(t, 8, 3)["obstacles"]);
}

TEST(LayoutGenerator, EveryLayoutKeepsItsContract) {
  const json t = robotTemplate();
  const apps::LayoutSettings settings;
  const apps::Scenario shipped = apps::parseScenario(t.dump(), "wheeled_robot", "template");
  int normal = 0, uniform = 0, pairs = 0, behind = 0;
  double angleMin = 10, angleMax = -10;
  for (int i = 0; i < 40; ++i) {
    const json layout = apps::generateLayout(t, 1, i, settings);
    const apps::Scenario sc = apps::parseScenario(layout.dump(), "wheeled_robot", "layout");
    const apps::ExperimentSpec& s = sc.spec;
    // What a user keeps: N, H, the solver and the guide as shipped (nothing stretched or set).
    EXPECT_EQ(layout["N"], t["N"]);
    EXPECT_EQ(layout["H"], t["H"]);
    EXPECT_EQ(layout["solver"], t["solver"]);
    EXPECT_EQ(layout.contains("guide"), t.contains("guide"));
    EXPECT_EQ(s.guidedMethods(), shipped.spec.guidedMethods());
    const Eigen::Vector2d start = s.x0.head(2), goal = s.goal.head(2);
    const double distance = (goal - start).norm();
    EXPECT_GE(distance, settings.minGoalDistance);
    EXPECT_LE(distance, settings.maxGoalDistance);
    const double angle = std::atan2(goal.y(), goal.x());
    angleMin = std::min(angleMin, angle);
    angleMax = std::max(angleMax, angle);
    behind += goal.x() < 0.0;
    const bool pair = layout["layout"]["kind"] == "pair";
    pairs += pair;
    const int count = static_cast<int>(s.obstacles.size());
    EXPECT_GE(count, pair ? 2 : 1);
    EXPECT_LE(count, (pair ? 2 : 1) + settings.maxBeside);
    // Across the straight line: one disc whose centre is within half a radius of it, or a pair
    // on either side of it whose gap is at most maxPairGap (narrower than the guide's clearance
    // on both sides: the way is around the pair).
    const Eigen::Vector2d along = (goal - start) / distance;
    auto offset = [&](const Eigen::VectorXd& c) {
      return along.x() * (c[1] - start.y()) - along.y() * (c[0] - start.x());
    };
    if (pair) {
      const auto &a = s.obstacles[0], &b = s.obstacles[1];
      EXPECT_GT(offset(a.center), 0.0) << "layout " << i;
      EXPECT_LT(offset(b.center), 0.0) << "layout " << i;
      const double gap = (a.center - b.center).norm() - a.radius - b.radius;
      EXPECT_GE(gap, -1e-12) << "layout " << i;
      EXPECT_LE(gap, settings.maxPairGap + 1e-12) << "layout " << i;
      EXPECT_LT(gap, 2.0 * s.guideSettings.clearance) << "layout " << i;
    } else {
      EXPECT_LE(std::abs(offset(s.obstacles[0].center)), 0.5 * s.obstacles[0].radius + 1e-12)
          << "layout " << i;
    }
    for (const auto& o : s.obstacles) {
      EXPECT_GE(o.radius, settings.minRadius);
      EXPECT_LE(o.radius, settings.maxRadius);
      EXPECT_GT((start - o.center).norm(), o.radius + settings.margin);
      EXPECT_GT((goal - o.center).norm(), o.radius + settings.margin);
    }
    ASSERT_TRUE(s.guidePath) << "the default gPC MPC follows a guide";
    (s.parameters[0].distributionName() == "normal" ? normal : uniform)++;
    // The paper's variance either way.
    EXPECT_NEAR(s.parameters[1].variance(), 1.5e-3, 1e-15);
  }
  EXPECT_GT(normal, 5);
  EXPECT_GT(uniform, 5);
  EXPECT_GT(pairs, 5);
  EXPECT_LT(pairs, 35);
  EXPECT_GT(behind, 5) << "goals behind the start";
  EXPECT_LT(angleMin, -2.0) << "goals in every direction";
  EXPECT_GT(angleMax, 2.0);
}

TEST(LayoutGenerator, RejectsSettingsOutOfRange) {
  const json t = robotTemplate();
  apps::LayoutSettings bad;
  bad.minRadius = 0.6;
  bad.maxRadius = 0.5;
  EXPECT_THROW(apps::generateLayout(t, 1, 0, bad), std::invalid_argument);
  apps::LayoutSettings share;
  share.pairShare = 1.5;
  EXPECT_THROW(apps::generateLayout(t, 1, 0, share), std::invalid_argument);
  apps::LayoutSettings impossible;
  impossible.margin = 5.0;  // no path keeps 5 m
  impossible.maxDraws = 20;
  EXPECT_THROW(apps::generateLayout(t, 1, 0, impossible), std::runtime_error);
  EXPECT_THROW(apps::generateLayout(t, 1, -1), std::invalid_argument);
}
