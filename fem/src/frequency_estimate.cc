#include "fem/frequency_estimate.h"

#include <algorithm>

namespace tuberflow::fem
{
double frequency_from_crossings(const std::vector<double>& times, const std::vector<double>& values)
{
  constexpr std::size_t min_crossings = 3;
  if (values.size() < 2 || times.size() != values.size())
    return 0.0;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  const double mid = (*lo + *hi) / 2.0;
  std::vector<double> crossings;
  for (std::size_t k = 1; k < values.size(); ++k)
  {
    const double a = values[k - 1] - mid, b = values[k] - mid;
    if ((a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0))
      crossings.push_back(times[k - 1] + (times[k] - times[k - 1]) * a / (a - b));
  }
  if (crossings.size() < min_crossings)
    return 0.0;
  // Consecutive crossings are half a period apart.
  return (crossings.size() - 1) / (2.0 * (crossings.back() - crossings.front()));
}
} // namespace tuberflow::fem
