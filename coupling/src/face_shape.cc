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
                                " is outside the supported range [1, " + std::to_string(max_degree) + "]");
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
  for (int i = 0; i <= degree_; ++i)
  {
    double v = inv_denominator_[i];
    for (int m = 0; m <= degree_; ++m)
      if (m != i)
        v *= s - points_[m];
    l[i] = v;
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
  std::int64_t sum = 0;
  int largest = 0;
  for (int a = 0; a < n; ++a)
  {
    N[a] = std::llrint(v[a] * shape_scale); // |N| <= 2: far inside int64
    sum += N[a];
    if (std::fabs(v[a]) > std::fabs(v[largest]))
      largest = a;
  }
  N[largest] += static_cast<std::int64_t>(shape_scale) - sum;
}
} // namespace tuberflow::coupling
