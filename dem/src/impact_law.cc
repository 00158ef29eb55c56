#include "dem/impact_law.h"


#include <algorithm>
#include <cmath>

namespace tuberflow::dem
{
std::pair<double, double> ImpactLaw::at_speed(double v) const
{
  const double h = std::max(v * v / (2.0 * gravity), 1e-12);
  double E = 0, e = 0;
  if (type == Type::power)
  {
    E = youngs_modulus_ref * std::pow(h / reference_height, youngs_modulus_exponent);
    e = restitution_ref * std::pow(h / reference_height, restitution_exponent);
  }
  else
  {
    if (h <= heights.front())
      E = youngs_moduli.front(), e = restitutions.front();
    else if (h >= heights.back())
      E = youngs_moduli.back(), e = restitutions.back();
    else
    {
      const std::size_t k = static_cast<std::size_t>(std::upper_bound(heights.begin(), heights.end(), h) - heights.begin());
      const double s = std::log(h / heights[k - 1]) / std::log(heights[k] / heights[k - 1]);
      E = youngs_moduli[k - 1] + s * (youngs_moduli[k] - youngs_moduli[k - 1]);
      e = restitutions[k - 1] + s * (restitutions[k] - restitutions[k - 1]);
    }
  }
  return {E, std::clamp(e, 1e-3, 1.0)};
}

ImpactLaw ImpactLaw::paper1_default()
{
  ImpactLaw l;
  l.type = Type::table;
  l.heights = {0.020, 0.500};
  l.youngs_moduli = {2.7e6, 5.7e6};
  l.restitutions = {0.66, 0.56};
  return l;
}

} // namespace tuberflow::dem
