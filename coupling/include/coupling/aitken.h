#pragma once
// Aitken's dynamic relaxation of a fixed-point iteration F = H(F) (the iterated coupling scheme:
// F = window load handed to the FEM, H(F) = window-averaged DEM contact load the particles then
// exert on the surface the FEM computed under F). With the residual r_i = H(F_i) - F_i,
//
//   F_{i+1} = F_i + omega_i r_i,
//   omega_0 = omega_init (each window),
//   omega_i = -omega_{i-1} r_{i-1} . (r_i - r_{i-1}) / |r_i - r_{i-1}|^2     (i >= 1),
//
// the vector form of Aitken's delta^2 method (Irons & Tuck 1969, Int. J. Numer. Meth. Eng. 1:
// 275-277), as used for partitioned fluid-structure interaction by Kuettler & Wall 2008
// (Comput. Mech. 43: 61-72) and in preCICE's "aitken" acceleration.
#include <vector>

namespace tuberflow::coupling
{
class AitkenRelaxation
{
public:
  explicit AitkenRelaxation(double initial_factor) : omega_init_(initial_factor) {}

  /// Starts a new window: the next update uses omega_init.
  void reset() { first_ = true; }

  /// F <- F + omega r (in place); returns the omega used.
  double update(std::vector<double>& F, const std::vector<double>& r);

private:
  double omega_init_;
  double omega_ = 0;
  bool first_ = true;
  std::vector<double> r_prev_;
};
} // namespace tuberflow::coupling
