// The stress-suite layout generator: reproducible, every layout as its contract says (the
// template's N, solver and guide kept; one obstacle or a narrow pair across the straight line,
// radii and counts in range, start and goal keeping the margin, goals behind the start too), and
// a valid scenario.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <numbers>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/layout_generator.hpp"
#include "gpcddp/apps/quadrotor_layout_generator.hpp"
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

namespace {
json quadrotorTemplate() {
  std::ifstream in(std::string(GPCDDP_DATA_DIR) + "/quadrotor.json");
  return json::parse(in);
}
}  // namespace

// The quadrotor's perturbed layouts: the route rotated about the vertical through the goal (the
// start's horizontal distance from the goal kept), the start's height in range, each sphere
// moved by at most the shift per axis from its rotated place and resized by at most the resize,
// start and goal clear, everything else the template's; reproducible; rotations of both signs.
TEST(QuadrotorLayoutGenerator, EveryLayoutKeepsItsContract) {
  const json t = quadrotorTemplate();
  const apps::QuadrotorLayoutSettings settings;
  EXPECT_EQ(apps::generateQuadrotorLayout(t, 3, 5), apps::generateQuadrotorLayout(t, 3, 5));
  EXPECT_NE(apps::generateQuadrotorLayout(t, 3, 5)["x0"],
            apps::generateQuadrotorLayout(t, 3, 6)["x0"]);
  const Eigen::Vector3d start0(t["x0"][0], t["x0"][1], t["x0"][2]);
  const Eigen::Vector3d goal(t["x_goal"][0], t["x_goal"][1], t["x_goal"][2]);
  int positive = 0, negative = 0;
  for (int i = 0; i < 20; ++i) {
    SCOPED_TRACE("layout " + std::to_string(i));
    const json layout = apps::generateQuadrotorLayout(t, 1, i, settings);
    const apps::Scenario sc = apps::parseScenario(layout.dump(), "quadrotor", "layout");
    const apps::ExperimentSpec& s = sc.spec;
    for (const char* kept :
         {"N", "H", "solver", "guide", "state_bounds", "parameters", "cost", "x_goal", "scaling"})
      EXPECT_EQ(layout[kept], t[kept]) << kept;
    const double angle = layout["layout"]["rotation"];
    ASSERT_LE(std::abs(angle), std::numbers::pi);
    (angle > 0 ? positive : negative) += 1;
    const Eigen::Rotation2Dd rotation(angle);
    const Eigen::Vector2d startXY = goal.head<2>() + rotation * (start0.head<2>() - goal.head<2>());
    EXPECT_NEAR((s.x0.head<2>() - startXY).norm(), 0.0, 1e-12);
    EXPECT_GE(s.x0[2] - goal.z(), settings.minStartHeight);
    EXPECT_LE(s.x0[2] - goal.z(), settings.maxStartHeight);
    EXPECT_EQ(s.x0.tail(9), Eigen::VectorXd::Zero(9));
    ASSERT_EQ(s.obstacles.size(), t["obstacles"].size());
    for (std::size_t o = 0; o < s.obstacles.size(); ++o) {
      const json& original = t["obstacles"][o];
      const Eigen::Vector3d c0(original["center"][0], original["center"][1], original["center"][2]);
      Eigen::Vector3d rotated = c0;
      rotated.head<2>() = goal.head<2>() + rotation * (c0.head<2>() - goal.head<2>());
      const Eigen::Vector3d shift = s.obstacles[o].center - rotated;
      EXPECT_LE(shift.cwiseAbs().maxCoeff(), settings.maxShift + 1e-12);
      EXPECT_LE(std::abs(s.obstacles[o].radius - original["radius"].get<double>()),
                settings.maxResize + 1e-12);
      EXPECT_GT((s.x0.head<3>() - s.obstacles[o].center).norm(),
                s.obstacles[o].radius + settings.margin);
      EXPECT_GT((goal - s.obstacles[o].center).norm(), s.obstacles[o].radius + settings.margin);
    }
    EXPECT_NE(s.guidePath, nullptr);
  }
  EXPECT_GT(positive, 3);
  EXPECT_GT(negative, 3);
  // A raised template (goal, start and spheres 5 m up): the start's height above the goal.
  json raised = t;
  raised["x_goal"][2] = 5.0;
  raised["x0"][2] = 8.0;
  for (auto& o : raised["obstacles"]) o["center"][2] = o["center"][2].get<double>() + 5.0;
  for (int i = 0; i < 5; ++i) {
    const double z = apps::generateQuadrotorLayout(raised, 1, i)["x0"][2];
    EXPECT_GE(z, 7.0);
    EXPECT_LE(z, 8.5);
  }
}

TEST(QuadrotorLayoutGenerator, RefusesSettingsOutOfRange) {
  const json t = quadrotorTemplate();
  apps::QuadrotorLayoutSettings s;
  s.maxResize = 0.3;  // the smallest shipped sphere (0.3 m) could vanish
  try {
    apps::generateQuadrotorLayout(t, 1, 0, s);
    ADD_FAILURE() << "a sphere that can vanish is accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacles[2].radius"), std::string::npos) << e.what();
  }
  json broken = t;
  broken["obstacles"][0].erase("center");
  EXPECT_THROW(apps::generateQuadrotorLayout(broken, 1, 0), std::invalid_argument);
  s = {};
  s.minStartHeight = 4.0;
  s.maxStartHeight = 3.0;
  EXPECT_THROW(apps::generateQuadrotorLayout(t, 1, 0, s), std::invalid_argument);
  EXPECT_THROW(apps::generateQuadrotorLayout(t, 1, -1), std::invalid_argument);
  s = {};
  s.margin = 50.0;  // no start keeps 50 m from the spheres
  s.maxDraws = 5;
  EXPECT_THROW(apps::generateQuadrotorLayout(t, 1, 0, s), std::runtime_error);
}
