#pragma once
// The shape functions of one FEM surface face (coupling/fem_part.h, FemSurface): for degree p the
// (p+1)^2 Lagrange products
//
//   N_ij(xi, eta) = l_i(xi) l_j(eta),   l_i(s) = prod_{m != i} (s - s_m) / (s_i - s_m),
//
// on the support points s_0 = 0 < s_1 < ... < s_p = 1, node (i, j) at index j (p+1) + i: the
// traces of the element's FE_Q(p) functions on the face (Hughes 2000, sec. 3.6; deal.II FE_Q).
// They are a partition of unity (sum N = 1) and reproduce linear fields (sum N X = X for an
// affine face), so a point force F at (xi, eta) mapped as f_a = N_a(xi, eta) F keeps the total
// force and its moment: the consistent nodal load of a point force (Zienkiewicz & Taylor 2000,
// vol. 1, sec. 2.4). Q2 corner, mid-side and centre nodes all receive their share.
#include <cstdint>
#include <vector>

namespace tuberflow::coupling
{
class FaceShape
{
public:
  static constexpr int max_degree = 4;
  static constexpr int max_nodes = (max_degree + 1) * (max_degree + 1);

  /// `support_points`: p + 1 ascending points in [0, 1] with 0 first and 1 last. Throws
  /// std::invalid_argument otherwise or if p > max_degree.
  explicit FaceShape(const std::vector<double>& support_points);

  int degree() const { return degree_; }
  int n_nodes() const { return (degree_ + 1) * (degree_ + 1); }

  /// N[j (p+1) + i] = l_i(xi) l_j(eta) for all nodes.
  void values(double xi, double eta, double* N) const;

  /// The same values in fixed point (coupling/fixed_point.h: units 2^-40), rounded so that they
  /// sum to exactly 2^40: the largest value takes the rounding remainder (deterministic).
  void fixed_values(double xi, double eta, std::int64_t* N) const;

private:
  void basis_1d(double s, double* l) const;

  int degree_ = 1;
  double points_[max_degree + 1] = {};
  double inv_denominator_[max_degree + 1] = {}; ///< 1 / prod_{m != i} (s_i - s_m)
};
} // namespace tuberflow::coupling
