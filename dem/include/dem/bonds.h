#pragma once
// Parallel bonds between spheres (Potyondy & Cundall 2004, "A bonded-particle model for rock",
// Int. J. Rock Mech. Min. Sci. 41:1329-1364), as in EDEM's "Hertz-Mindlin with bonding": an elastic
// cylinder of radius R_B glued between two spheres at a formation time, carrying a force and a
// moment that grow incrementally from zero, acting in addition to the Hertz-Mindlin contact force
// while the spheres overlap, and breaking for good when its tensile or shear stress exceeds the
// strength. Paper 2 (Sec. 2.2.2, Table 3) uses it for potato-soil agglomerates.
//
// Conventions (the input contract of advance_bond):
//   a, b     the pair's members, gid_a < gid_b (the neighbour list's canonical order)
//   n        unit normal from a to b (current step)
//   gap      |x_b - x_a| - R_a - R_b [m] (negative: overlap)
//   v_rel    velocity of b relative to a at the bond centre x_c = x_a + (R_a + gap/2) n [m/s]
//   w_rel    omega_b - omega_a [rad/s]; w_mean = (omega_a + omega_b) / 2 [rad/s]
// State (bond_slot::count doubles, stored with the pair after the contact law's history):
//   F_n n + F_t   force of the bond on b [N]; a receives -(F_n n + F_t). F_n > 0 compression,
//                 F_n < 0 tension.
//   M_n n + M_t   moment of the bond on b [N m] (twisting M_n, bending M_t); a receives
//                 -(M_n n + M_t) plus the torques of its force about the two centres.
// Increments per step dt (Potyondy & Cundall 2004, parallel bond; tests: tests/dem/test_bonds.cc):
//   dF_n = -v_n S_n A dt,  dF_t = -v_t S_t A dt,  dM_n = -w_n S_t J dt,  dM_t = -w_t S_n J/2 dt,
//   A = pi R_B^2,  J = pi R_B^4 / 2 (polar), I = J / 2 = pi R_B^4 / 4 (bending),
//   R_B = lambda min(R_a, R_b), v_n = v_rel . n, v_t = v_rel - v_n n, likewise w_n, w_t of w_rel.
// Before the increments the stored shear force F_t and bending moment M_t are rotated with the
// bond's frame: by the smallest rotation taking last step's normal to this step's, then about the
// new normal by the pair's mean spin (w_mean . n) dt (the contact-plane update of PFC3D), so that a
// rigidly moving pair keeps its bond loads.
// Breakage (tension positive): sigma = -F_n/A + 2|M_t| R_B/J > sigma_c  or
//                              tau   = |F_t|/A + |M_n| R_B/J  > tau_c.
// A broken bond exerts nothing from the step it breaks on and is never re-formed unless
// DemSolver::form_bonds is asked to (reform_broken).
#include "dem/vec3.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace tuberflow::dem
{
constexpr double bond_pi = 3.14159265358979323846;

/// Constants of one bond class (a class of material pairs, e.g. soil-soil, potato-soil).
struct BondClass
{
  std::string name;
  double normal_stiffness = 0; ///< S_n, normal stiffness per unit area [N/m^3], > 0
  double shear_stiffness = 0;  ///< S_t, shear stiffness per unit area [N/m^3], > 0
  double normal_strength = 0;  ///< sigma_c, critical (tensile) normal stress [Pa], > 0
  double shear_strength = 0;   ///< tau_c, critical shear stress [Pa], > 0
  /// lambda: bond radius R_B = lambda min(R_a, R_b) [-], > 0 (Potyondy & Cundall's radius
  /// multiplier; 1 = the bond is as wide as the smaller sphere). EDEM asks for R_B itself ("bonded
  /// disk radius"): for monodisperse spheres lambda = R_B / R.
  double radius_multiplier = 1;
};

/// Which material pairs bond, with which constants, and when a pair is close enough to bond.
struct BondParameters
{
  std::vector<BondClass> classes; ///< empty: no bonds (the pair history has no bond slots)
  int n_materials = 0;
  std::vector<int> class_of; ///< n_materials x n_materials, symmetric; -1: the pair never bonds
  /// A pair bonds when its centre distance is below contact_radius_ratio (R_a + R_b) +
  /// formation_gap, i.e. when its surface gap is below formation_gap (Paper 2: 0.5 mm) or when the
  /// contact spheres of radius contact_radius_ratio R overlap (Paper 2: 5.5 mm / 5 mm = 1.1).
  double formation_gap = 0;        ///< [m], >= 0
  double contact_radius_ratio = 1; ///< [-], >= 1

  bool enabled() const { return !classes.empty(); }
  /// Makes an n x n table without bondable pairs.
  void set_materials(int n);
  /// Declares that materials mi and mj (either order) bond with class c.
  void set_class(int mi, int mj, int c);
  int pair_class(int mi, int mj) const { return class_of[mi * n_materials + mj]; }
  /// Centre distance below which a pair of radii R_a, R_b bonds [m].
  double formation_distance(double R_a, double R_b) const
  {
    return contact_radius_ratio * (R_a + R_b) + formation_gap;
  }
  /// Largest surface gap an intact bond of class c between R_a and R_b can have [m]: its gap at
  /// formation plus the stretch sigma_c / S_n at which pure tension breaks it (F_n = -S_n A
  /// stretch). A bond found beyond it (only possible through the drift of the incremental update)
  /// breaks; this bounds the distance at which bonded pairs must stay in the neighbour list.
  double max_intact_gap(int c, double R_a, double R_b) const
  {
    return formation_distance(R_a, R_b) - (R_a + R_b) +
           classes[c].normal_strength / classes[c].normal_stiffness;
  }
  /// Largest max_intact_gap over all classes for radii up to r_max [m]: the extra reach of the
  /// neighbour list and the ghost layer for bonded pairs.
  double reach(double r_max) const;
  /// Throws std::invalid_argument naming the first bad value.
  void validate() const;
};

/// Bond state layout: doubles after the contact law's history in every pair's history.
namespace bond_slot
{
constexpr int state = 0;  ///< 0: never bonded, 1: intact, -1: broken
constexpr int normal = 1; ///< n at the last update (3)
constexpr int F_n = 4;    ///< normal force on b [N]
constexpr int F_t = 5;    ///< shear force on b (3) [N]
constexpr int M_n = 8;    ///< twisting moment on b [N m]
constexpr int M_t = 9;    ///< bending moment on b (3) [N m]
constexpr int count = 12;
} // namespace bond_slot
constexpr double bond_intact = 1.0;
constexpr double bond_broken = -1.0;

/// Cross-section of a bond between spheres of radii R_a and R_b.
struct BondSection
{
  double R_B; ///< lambda min(R_a, R_b) [m]
  double A;   ///< pi R_B^2 [m^2]
  double J;   ///< pi R_B^4 / 2 [m^4]
};
inline BondSection bond_section(const BondClass& c, double R_a, double R_b)
{
  const double R = c.radius_multiplier * std::min(R_a, R_b);
  const double R2 = R * R;
  return {R, bond_pi * R2, 0.5 * bond_pi * R2 * R2};
}

struct BondKinematics
{
  Vec3 n;
  double gap = 0;
  Vec3 v_rel;
  Vec3 w_rel;
  Vec3 w_mean;
  double R_a = 0, R_b = 0;
};

struct BondResult
{
  enum class Outcome
  {
    intact,
    broken_stress,    ///< sigma > sigma_c or tau > tau_c
    broken_separation ///< gap > BondParameters::max_intact_gap
  } outcome = Outcome::intact;
  Vec3 force_on_a;  ///< -(F_n n + F_t) [N] (zero if broken)
  Vec3 moment_on_a; ///< -(M_n n + M_t) [N m] (zero if broken)
};

/// Tensile and shear stress of a bond state (tension positive) [Pa]:
/// sigma = -F_n/A + 2|M_t| R_B/J, tau = |F_t|/A + |M_n| R_B/J.
struct BondStress
{
  double sigma, tau;
};
inline BondStress bond_stress(const double* s, const BondSection& g)
{
  const Vec3 Ft{s[bond_slot::F_t], s[bond_slot::F_t + 1], s[bond_slot::F_t + 2]};
  const Vec3 Mt{s[bond_slot::M_t], s[bond_slot::M_t + 1], s[bond_slot::M_t + 2]};
  return {-s[bond_slot::F_n] / g.A + 2.0 * norm(Mt) * g.R_B / g.J,
          norm(Ft) / g.A + std::abs(s[bond_slot::M_n]) * g.R_B / g.J};
}

/// Rotates a vector lying in the old bond plane (normal n_old) into the new one (normal n_new) by
/// the smallest rotation taking n_old to n_new (Rodrigues: with k = n_old x n_new, c = n_old .
/// n_new, v' = c v + k x v + k (k . v) / (1 + c)), then about n_new by the angle `twist` [rad];
/// finally removes any round-off component along n_new.
inline Vec3 rotate_with_bond_frame(const Vec3& v, const Vec3& n_old, const Vec3& n_new,
                                   double twist)
{
  const double c = dot(n_old, n_new);
  const Vec3 k = cross(n_old, n_new);
  Vec3 r = v;
  if (1.0 + c > 0.0) // n_new = -n_old (a half turn in one step) has no unique smallest rotation
    r = c * v + cross(k, v) + (dot(k, v) / (1.0 + c)) * k;
  if (twist != 0.0)
    r = std::cos(twist) * r + std::sin(twist) * cross(n_new, r);
  return r - dot(r, n_new) * n_new;
}

/// Starts a bond in state s (bond_slot::count doubles): intact, stress free, frame normal n.
inline void form_bond(double* s, const Vec3& n)
{
  for (int c = 0; c < bond_slot::count; ++c)
    s[c] = 0.0;
  s[bond_slot::state] = bond_intact;
  s[bond_slot::normal] = n.x, s[bond_slot::normal + 1] = n.y, s[bond_slot::normal + 2] = n.z;
}

/// Marks a bond broken and clears its loads (the state remembers that the pair was bonded).
inline void break_bond(double* s)
{
  for (int c = 0; c < bond_slot::count; ++c)
    s[c] = 0.0;
  s[bond_slot::state] = bond_broken;
}

/// One time step of an intact bond (see the header comment): separation check, frame rotation,
/// increments, strength check. Updates s in place; returns the loads on a (zero if it broke).
inline BondResult advance_bond(const BondParameters& bp, int cls, const BondKinematics& k,
                               double dt, double* s)
{
  BondResult out;
  if (k.gap > bp.max_intact_gap(cls, k.R_a, k.R_b))
  {
    break_bond(s);
    out.outcome = BondResult::Outcome::broken_separation;
    return out;
  }
  const BondClass& c = bp.classes[cls];
  const BondSection g = bond_section(c, k.R_a, k.R_b);
  const Vec3 n_old{s[bond_slot::normal], s[bond_slot::normal + 1], s[bond_slot::normal + 2]};
  const double twist = dot(k.w_mean, k.n) * dt;
  Vec3 Ft = rotate_with_bond_frame(
      {s[bond_slot::F_t], s[bond_slot::F_t + 1], s[bond_slot::F_t + 2]}, n_old, k.n, twist);
  Vec3 Mt = rotate_with_bond_frame(
      {s[bond_slot::M_t], s[bond_slot::M_t + 1], s[bond_slot::M_t + 2]}, n_old, k.n, twist);
  const double v_n = dot(k.v_rel, k.n);
  const Vec3 v_t = k.v_rel - v_n * k.n;
  const double w_n = dot(k.w_rel, k.n);
  const Vec3 w_t = k.w_rel - w_n * k.n;
  const double F_n = s[bond_slot::F_n] - v_n * c.normal_stiffness * g.A * dt;
  Ft -= (c.shear_stiffness * g.A * dt) * v_t;
  const double M_n = s[bond_slot::M_n] - w_n * c.shear_stiffness * g.J * dt;
  Mt -= (c.normal_stiffness * 0.5 * g.J * dt) * w_t;

  s[bond_slot::normal] = k.n.x, s[bond_slot::normal + 1] = k.n.y, s[bond_slot::normal + 2] = k.n.z;
  s[bond_slot::F_n] = F_n;
  s[bond_slot::F_t] = Ft.x, s[bond_slot::F_t + 1] = Ft.y, s[bond_slot::F_t + 2] = Ft.z;
  s[bond_slot::M_n] = M_n;
  s[bond_slot::M_t] = Mt.x, s[bond_slot::M_t + 1] = Mt.y, s[bond_slot::M_t + 2] = Mt.z;

  const BondStress st = bond_stress(s, g);
  if (st.sigma > c.normal_strength || st.tau > c.shear_strength)
  {
    break_bond(s);
    out.outcome = BondResult::Outcome::broken_stress;
    return out;
  }
  out.force_on_a = -(F_n * k.n + Ft);
  out.moment_on_a = -(M_n * k.n + Mt);
  return out;
}

/// Global bond counts per class (DemSolver::bond_counts, collective).
struct BondCounts
{
  std::vector<std::string> names;
  std::vector<std::int64_t> formed; ///< bonds created by form_bonds since the start of the run
  std::vector<std::int64_t> intact; ///< bonds intact now
  std::vector<std::int64_t> broken; ///< bonds broken since the start (stress or separation)
  /// formed - intact - broken: bonds lost because a member left the domain.
};

/// One bond as seen by the rank that owns its lower-gid member (DemSolver::local_bonds).
struct BondView
{
  std::int64_t a = 0, b = 0; ///< global ids, a < b
  int bond_class = -1;
  double state = 0;        ///< bond_intact or bond_broken
  double F_n = 0, M_n = 0; ///< [N], [N m]
  Vec3 F_t, M_t, normal;   ///< [N], [N m], [-]
};

/// Estimate of the largest stable time step of velocity Verlet for a sphere of radius R and mass m
/// held by bonds of class c [s]: 2 / omega_max with the Gershgorin-type bound
///   omega_max^2 = 2 Z [ (S_n + S_t) A / m + (S_t A R^2 + S_n J/2 + S_t J) / I ],
/// I = 2/5 m R^2, every bond's translational and rotational stiffnesses summed (conservative), the
/// factor 2 for neighbours moving in antiphase and Z = 12 bonds (kissing number of equal spheres).
double bond_stable_time_step(const BondClass& c, double R, double m);
} // namespace tuberflow::dem
