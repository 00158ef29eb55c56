#include "coupling/face_shape.h"

#include "coupling/fixed_point.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tuberflow::coupling
{
FaceShape::FaceShape(const std::vector<double>& s)
{
  const int p = static_cast<int>(s.size()) - 1;
  if (p < 1 || p > max_degree)
    throw std::invalid_argument("FEM surface: face degree " + std::to_string(p) +
                                " is outside the supported range [1, " +
                                std::to_string(max_degree) + "]");
  if (s.front() != 0.0 || s.back() != 1.0)
    throw std::invalid_argument("FEM surface: support points must start at 0 and end at 1");
  for (int i = 1; i <= p; ++i)
    if (!(s[i] > s[i - 1]))
      throw std::invalid_argument("FEM surface: support points must be strictly ascending");
  degree_ = p;
  for (int i = 0; i <= p; ++i)
  {
    points_[i] = s[i];
    double d = 1;
    for (int m = 0; m <= p; ++m)
      if (m != i)
        d *= s[i] - s[m];
    inv_denominator_[i] = 1.0 / d;
  }
}

void FaceShape::basis_1d(double s, double* l) const
{
  // l_i = inv_denominator_i prod_{m < i} (s - s_m) prod_{m > i} (s - s_m), with prefix and
  // suffix products (no branch per factor).
  const int q = degree_ + 1;
  double d[max_degree + 1], suffix[max_degree + 2];
  for (int m = 0; m < q; ++m)
    d[m] = s - points_[m];
  suffix[q] = 1.0;
  for (int m = q - 1; m >= 0; --m)
    suffix[m] = suffix[m + 1] * d[m];
  double prefix = 1.0;
  for (int i = 0; i < q; ++i)
  {
    l[i] = inv_denominator_[i] * prefix * suffix[i + 1];
    prefix *= d[i];
  }
}

void FaceShape::values(double xi, double eta, double* N) const
{
  double lx[max_degree + 1], ly[max_degree + 1];
  basis_1d(xi, lx);
  basis_1d(eta, ly);
  const int q = degree_ + 1;
  for (int j = 0; j < q; ++j)
    for (int i = 0; i < q; ++i)
      N[j * q + i] = lx[i] * ly[j];
}

void FaceShape::fixed_values(double xi, double eta, std::int64_t* N) const
{
  double v[max_nodes];
  values(xi, eta, v);
  const int n = n_nodes();
  // |N| <= 2, so |N 2^40| < 2^51: adding and subtracting 1.5 * 2^52 rounds to nearest (even).
  constexpr double magic = 6755399441055744.0;
  std::int64_t sum = 0;
  int largest = 0;
  for (int a = 0; a < n; ++a)
  {
    N[a] = static_cast<std::int64_t>((v[a] * shape_scale + magic) - magic);
    sum += N[a];
    largest = v[a] > v[largest] ? a : largest; // the largest value is positive (they sum to 1)
  }
  N[largest] += static_cast<std::int64_t>(shape_scale) - sum;
}
} // namespace tuberflow::coupling
