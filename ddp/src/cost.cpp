#include "gpcddp/ddp/cost.hpp"

namespace gpcddp::ddp {

double costValue(const Cost& cost, int k, int horizon, const ConstVectorRef& x,
                 const ConstVectorRef& u) {
  auto data = cost.createData(static_cast<int>(x.size()), static_cast<int>(u.size()));
  if (k < horizon)
    cost.calc(*data, k, x, u);
  else
    cost.calcTerminal(*data, x);
  return data->value;
}

}  // namespace gpcddp::ddp
