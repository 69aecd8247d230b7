#include "gpcddp/montecarlo/clopper_pearson.hpp"

#include <boost/math/distributions/beta.hpp>
#include <stdexcept>

namespace gpcddp::montecarlo {

ProportionInterval clopperPearson(long successes, long trials, double confidence) {
  if (trials < 1 || successes < 0 || successes > trials)
    throw std::invalid_argument("clopperPearson: need 0 <= successes <= trials and trials >= 1");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("clopperPearson: confidence must be in (0, 1)");
  const double alpha = 1.0 - confidence, x = static_cast<double>(successes),
               n = static_cast<double>(trials);
  ProportionInterval r;
  r.estimate = x / n;
  r.lower = successes == 0 ? 0.0
                           : boost::math::quantile(
                                 boost::math::beta_distribution<double>(x, n - x + 1), alpha / 2);
  r.upper = successes == trials
                ? 1.0
                : boost::math::quantile(boost::math::beta_distribution<double>(x + 1, n - x),
                                        1 - alpha / 2);
  return r;
}

}  // namespace gpcddp::montecarlo
