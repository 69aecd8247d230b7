// The stress-suite layout generator: reproducible, every layout as its contract says (an obstacle
// across the straight line, radii and counts in range, start, goal and a guide path keeping the
// margin, N from the path length), and a valid scenario.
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
  int normal = 0, uniform = 0;
  double angleMin = 10, angleMax = -10;
  for (int i = 0; i < 40; ++i) {
    const json layout = apps::generateLayout(t, 1, i, settings);
    const apps::Scenario sc = apps::parseScenario(layout.dump(), "wheeled_robot", "layout");
    const apps::ExperimentSpec& s = sc.spec;
    const Eigen::Vector2d start = s.x0.head(2), goal = s.goal.head(2);
    const double distance = (goal - start).norm();
    EXPECT_GE(distance, settings.minGoalDistance);
    EXPECT_LE(distance, settings.maxGoalDistance);
    const double angle = std::atan2(goal.y(), goal.x());
    angleMin = std::min(angleMin, angle);
    angleMax = std::max(angleMax, angle);
    const int count = static_cast<int>(s.obstacles.size());
    EXPECT_GE(count, settings.minObstacles);
    EXPECT_LE(count, settings.maxObstacles);
    // The first obstacle lies across the straight line (its centre within half a radius of it).
    const Eigen::Vector2d along = (goal - start) / distance;
    const Eigen::Vector2d c = s.obstacles[0].center;
    const double offset = std::abs(along.x() * (c - start).y() - along.y() * (c - start).x());
    EXPECT_LE(offset, 0.5 * s.obstacles[0].radius + 1e-12) << "layout " << i;
    for (const auto& o : s.obstacles) {
      EXPECT_GE(o.radius, settings.minRadius);
      EXPECT_LE(o.radius, settings.maxRadius);
      EXPECT_GT((start - o.center).norm(), o.radius + settings.margin);
      EXPECT_GT((goal - o.center).norm(), o.radius + settings.margin);
    }
    ASSERT_TRUE(s.guidePath) << "the guide is on in generated layouts";
    EXPECT_GE(s.guidePath->clearanceFrom(s.obstacles), settings.margin - 1e-9) << "layout " << i;
    const double length = layout["layout"]["path_length"].get<double>();
    EXPECT_NEAR(s.guidePath->length(), length, 1e-9);
    EXPECT_EQ(s.horizon, static_cast<int>(std::ceil(length / (settings.nominalSpeed * s.dt))));
    (s.parameters[0].distributionName() == "normal" ? normal : uniform)++;
    // The paper's variance either way.
    EXPECT_NEAR(s.parameters[1].variance(), 1.5e-3, 1e-15);
  }
  EXPECT_GT(normal, 5);
  EXPECT_GT(uniform, 5);
  EXPECT_LT(angleMin, -2.0) << "goals in every direction";
  EXPECT_GT(angleMax, 2.0);
}

TEST(LayoutGenerator, RejectsSettingsOutOfRange) {
  const json t = robotTemplate();
  apps::LayoutSettings bad;
  bad.minRadius = 0.6;
  bad.maxRadius = 0.5;
  EXPECT_THROW(apps::generateLayout(t, 1, 0, bad), std::invalid_argument);
  apps::LayoutSettings impossible;
  impossible.margin = 5.0;  // no path keeps 5 m
  impossible.maxDraws = 20;
  EXPECT_THROW(apps::generateLayout(t, 1, 0, impossible), std::runtime_error);
  EXPECT_THROW(apps::generateLayout(t, 1, -1), std::invalid_argument);
}
