#include "coupling/aitken.h"

#include <cstddef>

namespace tuberflow::coupling
{
double AitkenRelaxation::update(std::vector<double>& F, const std::vector<double>& r)
{
  if (first_)
    omega_ = omega_init_;
  else
  {
    double num = 0, den = 0;
    for (std::size_t k = 0; k < r.size(); ++k)
    {
      const double dr = r[k] - r_prev_[k];
      num += r_prev_[k] * dr;
      den += dr * dr;
    }
    if (den > 0) // r_i == r_{i-1}: keep omega (the iteration has stalled or converged)
      omega_ = -omega_ * num / den;
  }
  first_ = false;
  r_prev_ = r;
  for (std::size_t k = 0; k < F.size(); ++k)
    F[k] += omega_ * r[k];
  return omega_;
}
} // namespace tuberflow::coupling
