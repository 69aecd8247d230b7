#pragma once
// Seeded perturbed layouts of the quadrotor scenario for its stress suite, made as a user edits
// the shipped scenario (data/quadrotor.json): the route is rotated about the vertical axis
// through the goal by an angle drawn in (-pi, pi], the start flies at another height above the
// goal (the shipped one: 3 m), and every
// sphere is moved by up to `maxShift` along each axis and resized by up to `maxResize`; N, H, the
// parameters, the solver settings, the guide and the tilt bounds stay the template's.
//
// A layout is kept when the start and the goal keep `margin` from every sphere's surface and a
// path around the spheres keeps it too (mpc::GuidePath::plan, 26-connected grid); otherwise it is
// drawn again. Layout i of seed S is the first accepted draw of the stream (S, i, Layouts): the
// same layouts for any number of layouts asked for, any thread count and any machine.

#include <cstdint>

#include <nlohmann/json.hpp>

namespace gpcddp::apps {

struct QuadrotorLayoutSettings {
  double maxShift = 0.3;                              ///< [m] per axis, each sphere's centre
  double maxResize = 0.1;                             ///< [m] each sphere's radius, +-
  double minStartHeight = 2.0, maxStartHeight = 3.5;  ///< [m] the start's z above the goal's
  double margin = 0.15;                               ///< [m] kept by start, goal and a path
  int maxDraws = 1000;                                ///< per layout, before giving up
};

/// Layout `index` of `seed` as a complete scenario (the template with x0 and obstacles replaced;
/// "layout" holds {"seed", "index", "kind": "perturbed", "rotation"} with the rotation in rad).
/// Throws std::invalid_argument on settings out of range or a template without x0, x_goal (3
/// positions each) and obstacles, or with a sphere whose radius cannot shrink by maxResize
/// (naming the field), std::runtime_error when no draw passes within maxDraws.
nlohmann::json generateQuadrotorLayout(const nlohmann::json& templateScenario, std::uint64_t seed,
                                       int index, const QuadrotorLayoutSettings& settings = {});

}  // namespace gpcddp::apps
