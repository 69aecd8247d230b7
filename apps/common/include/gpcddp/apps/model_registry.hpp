#pragma once
// The models the experiment programs can run, by the name a scenario file gives in "model". The
// paper's two (wheeled_robot, quadrotor) are registered from the start; a program adds its own
// with registerModel() before calling experimentMain (docs/own_model.md walks through one), and
// then reads scenario files for it, runs the three methods and writes the same HDF5 file.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gpcddp/ddp/parametric_model.hpp"

namespace gpcddp::apps {

struct ModelEntry {
  std::string name;  ///< the scenario's "model": lower case letters, digits and '_'
  /// Builds the model for the scenario's time step dt [s] (> 0). May throw
  /// std::invalid_argument (reported as an error of the scenario's "dt").
  std::function<std::shared_ptr<const ddp::ParametricModel>(double dt)> make;
  /// State indices of the position (2 or 3, distinct): where obstacles, the guide path and the
  /// goal tolerance apply.
  std::vector<int> positions;
};

/// Adds a model. Throws std::invalid_argument for a name already taken or not of the allowed
/// form, an empty factory, or positions not 2 or 3 distinct indices >= 0 (checked against the
/// state size when a scenario builds the model). Thread-safe.
void registerModel(ModelEntry entry);
/// The model registered under this name, or nullptr.
const ModelEntry* findModel(const std::string& name);
/// The registered names, sorted (for messages and --help).
std::vector<std::string> registeredModelNames();

}  // namespace gpcddp::apps
