#include "gpcddp/apps/model_registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"

namespace gpcddp::apps {
namespace {

// The paper's models are registered when the registry is first used (no static initialization
// order to rely on).
struct Registry {
  Registry() {
    entries["wheeled_robot"] = {
        "wheeled_robot", [](double dt) { return std::make_shared<ddp::WheeledRobot>(dt); }, {0, 1}};
    entries["quadrotor"] = {
        "quadrotor", [](double dt) { return std::make_shared<ddp::Quadrotor>(dt); }, {0, 1, 2}};
  }
  std::mutex mutex;
  std::map<std::string, ModelEntry> entries;
};

void validate(const ModelEntry& e) {
  const bool nameOk = !e.name.empty() && std::all_of(e.name.begin(), e.name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
  if (!nameOk)
    throw std::invalid_argument("registerModel: name '" + e.name +
                                "' must be non-empty lower case letters, digits and '_'");
  if (!e.make) throw std::invalid_argument("registerModel '" + e.name + "': no factory");
  std::vector<int> sorted = e.positions;
  std::sort(sorted.begin(), sorted.end());
  if (sorted.size() < 2 || sorted.size() > 3 || sorted.front() < 0 ||
      std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw std::invalid_argument("registerModel '" + e.name +
                                "': positions must be 2 or 3 distinct state indices >= 0");
}

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void registerModel(ModelEntry entry) {
  validate(entry);
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  if (r.entries.count(entry.name) != 0)
    throw std::invalid_argument("registerModel: '" + entry.name + "' is registered already");
  r.entries.emplace(entry.name, std::move(entry));
}

const ModelEntry* findModel(const std::string& name) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = r.entries.find(name);
  return it == r.entries.end() ? nullptr : &it->second;
}

std::vector<std::string> registeredModelNames() {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, entry] : r.entries) names.push_back(name);
  return names;
}

}  // namespace gpcddp::apps
