#include "gpcddp/ddp/problem.hpp"

#include <stdexcept>
#include <string>

namespace gpcddp::ddp {

int OptimalControlProblem::constraintRows() const {
  int rows = 0;
  for (const auto& c : constraints) rows += c->count();
  return rows;
}

void OptimalControlProblem::validate() const {
  if (!dynamics) throw std::invalid_argument("problem: dynamics is null");
  if (!cost) throw std::invalid_argument("problem: cost is null");
  if (horizon < 1)
    throw std::invalid_argument("problem: horizon " + std::to_string(horizon) +
                                " is out of range: must be >= 1");
  const int m = controlSize();
  if (controlLower.size() != m || controlUpper.size() != m)
    throw std::invalid_argument("problem: control bounds must have size " + std::to_string(m));
  for (int i = 0; i < m; ++i)
    if (!(controlLower[i] <= controlUpper[i]))
      throw std::invalid_argument("problem: control bound " + std::to_string(i) +
                                  " has lower > upper (or NaN)");
  const int n = dynamics->stateSize();
  cost->checkSizes(n, m, horizon);
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const auto& c = constraints[i];
    const std::string which = "problem: constraints[" + std::to_string(i) + "]";
    if (!c) throw std::invalid_argument(which + " is null");
    if (c->count() < 1) throw std::invalid_argument(which + " has no rows");
    try {
      c->checkSizes(n, m, horizon);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(which + ": " + e.what());
    }
  }
}

}  // namespace gpcddp::ddp
