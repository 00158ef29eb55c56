#pragma once
// Contact laws composed from orthogonal parts (normal spring + dashpot, Mindlin tangential spring
// with Coulomb truncation, rolling resistance). A law is a small value type whose call operator
// *returns* the contact force; the combination is chosen once per run (see ContactModel), so the
// hot loop contains no virtual call and no branch on the model.
//
// Sign conventions (the input contract of every law):
//   n        unit normal pointing from body a to body b
//   overlap  delta = r_a + r_b - |x_b - x_a| > 0
//   v_rel    velocity of b relative to a at the contact point (translation + rotation)
//   w_rel    omega_a - omega_b, relative angular velocity (rolling)
//   history  per-contact state, `history_size` doubles, zero at first touch
// Output: force on a (force on b is its negative) and the rolling torque on a (on b: negative);
// the torque of the tangential force about each centre is added by the caller with its lever arm.
#include "dem/material.h"
#include "dem/restitution.h"
#include "dem/vec3.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <variant>

namespace tuberflow::dem
{
struct ContactKinematics
{
  Vec3 n;
  double overlap = 0;
  Vec3 v_rel;
  Vec3 w_rel;
  double R_eff = 0;       ///< R* = (1/R_a + 1/R_b)^-1 [m] (R_a for a wall)
  double m_eff = 0;       ///< m* = (1/m_a + 1/m_b)^-1 [kg] (m_a for a wall)
  double I_roll_eff = 0;  ///< EPSD only: (1/(I_a + m_a R_a^2) + 1/(I_b + m_b R_b^2))^-1 [kg m^2]
};

struct ContactResult
{
  Vec3 force_on_a;
  Vec3 rolling_torque_on_a;
  double normal_force = 0; ///< magnitude of the (clamped) normal force [N], for sensors
};

/// Numerical options shared by all laws.
struct ContactOptions
{
  double dt = 0;                 ///< time step [s]
  bool limit_normal_force = true; ///< clamp the total normal force at zero (no tension)
  double linear_kn = 0;          ///< linear law: normal stiffness k_n [N/m]
  double linear_kt_ratio = 2.0 / 7.0; ///< linear law: k_t / k_n [-]
  double epsd_damping_ratio = 0.3; ///< EPSD: viscous damping ratio eta_r of the rolling dashpot [-]
  std::shared_ptr<const BetaTable> beta_table; ///< adaptive model: beta of a contact's own e
};

/// The elastic and damping constants a contact uses: the pair's, or its own (adaptive model).
struct ContactConstants
{
  double E_star, G_star, beta, sqrt_St_over_Sn;
};

// ------------------------------------------------------------------------------------------------
// Normal parts: elastic force, the normal and tangential stiffnesses, and the dashpot coefficient.
struct NormalResponse
{
  double f_elastic; ///< elastic normal force [N]
  double S_n;       ///< normal contact stiffness [N/m]
  double S_t;       ///< tangential contact stiffness [N/m]
  double gamma_n;   ///< normal dashpot coefficient [N s/m]
  double gamma_t;   ///< tangential dashpot coefficient [N s/m]
};

/// Hertz (1882) normal spring with Mindlin (1949) no-slip tangential stiffness and the Tsuji et al.
/// (1992) dashpot, as in EDEM's Hertz–Mindlin (no slip):
///   F_n = 4/3 E* sqrt(R*) delta^(3/2),  S_n = 2 E* sqrt(R* delta),  S_t = 8 G* sqrt(R* delta),
///   gamma = -2 sqrt(5/6) beta sqrt(S m*).
struct HertzNormal
{
  static NormalResponse response(const ContactKinematics& k, const ContactConstants& p,
                                 const ContactOptions&)
  {
    const double sqrt_Rd = std::sqrt(k.R_eff * k.overlap);
    const double S_n = 2.0 * p.E_star * sqrt_Rd;
    const double S_t = 8.0 * p.G_star * sqrt_Rd;
    constexpr double two_sqrt_5_6 = 1.8257418583505538; // 2 sqrt(5/6)
    const double gamma_n = -two_sqrt_5_6 * p.beta * std::sqrt(S_n * k.m_eff);
    // sqrt(S_t m*) = sqrt(S_n m*) sqrt(S_t / S_n), and S_t / S_n = 4 G* / E* is a pair constant.
    return {2.0 / 3.0 * S_n * k.overlap, S_n, S_t, gamma_n, gamma_n * p.sqrt_St_over_Sn};
  }
};

/// Linear spring–dashpot (Cundall & Strack 1979): F_n = k_n delta, k_t = ratio k_n,
/// gamma = -2 beta sqrt(k m*), which with beta = ln e / sqrt(ln^2 e + pi^2) gives exactly e.
struct LinearNormal
{
  static NormalResponse response(const ContactKinematics& k, const ContactConstants& p,
                                 const ContactOptions& o)
  {
    const double kn = o.linear_kn, kt = o.linear_kt_ratio * o.linear_kn;
    return {kn * k.overlap, kn, kt, -2.0 * p.beta * std::sqrt(kn * k.m_eff),
            -2.0 * p.beta * std::sqrt(kt * k.m_eff)};
  }
};

/// Rotate a history vector into the current tangent plane keeping its length (objectivity under
/// rigid rotation of the contact pair).
inline Vec3 project_to_tangent_plane(const Vec3& h, const Vec3& n)
{
  const double h2 = norm2(h);
  if (h2 == 0.0)
    return h;
  Vec3 p = h - dot(h, n) * n;
  const double p2 = norm2(p);
  return p2 > 0.0 ? std::sqrt(h2 / p2) * p : Vec3{};
}

// ------------------------------------------------------------------------------------------------
// Rolling parts.
struct NoRolling
{
  static constexpr int history_size = 0;
  static Vec3 torque(const ContactKinematics&, const PairProperties&, const NormalResponse&,
                     double, double*, const ContactOptions&)
  {
    return {};
  }
};

/// Constant directional torque (model A of Ai et al. 2011; EDEM "rolling friction" with the
/// relative rolling velocity): M_r = -mu_r R* F_n,el w_r / |w_r|, w_r the tangential part of
/// omega_a - omega_b.
struct ConstantTorqueRolling
{
  static constexpr int history_size = 0;
  static Vec3 torque(const ContactKinematics& k, const PairProperties& p, const NormalResponse& r,
                     double, double*, const ContactOptions&)
  {
    const Vec3 w_r = k.w_rel - dot(k.w_rel, k.n) * k.n;
    const double w = norm(w_r);
    if (w == 0.0)
      return {};
    return (-p.rolling_friction * k.R_eff * r.f_elastic / w) * w_r;
  }
};

/// Elastic–plastic spring–dashpot rolling resistance (model C of Ai, Chen, Rotter & Ooi 2011,
/// Powder Technol. 206): spring M_k += -k_r w_r dt, k_r = 2.25 S_n mu_r^2 R*^2, limited to
/// |M_k| <= mu_r R* F_n; dashpot M_d = -C_r w_r, C_r = 2 eta_r sqrt(I_r k_r), switched off while
/// the spring is at its plastic limit. Does not chatter at rest.
struct EpsdRolling
{
  static constexpr int history_size = 3;
  static Vec3 torque(const ContactKinematics& k, const PairProperties& p, const NormalResponse& r,
                     double dt, double* h, const ContactOptions& o)
  {
    const Vec3 w_r = k.w_rel - dot(k.w_rel, k.n) * k.n;
    const double k_r = 2.25 * r.S_n * p.rolling_friction * p.rolling_friction * k.R_eff * k.R_eff;
    Vec3 M = project_to_tangent_plane({h[0], h[1], h[2]}, k.n) - (k_r * dt) * w_r;
    const double M_max = p.rolling_friction * k.R_eff * r.f_elastic;
    const double M_abs = norm(M);
    Vec3 M_d;
    if (M_abs > M_max)
      M *= M_max / M_abs;
    else
      M_d = (-2.0 * o.epsd_damping_ratio * std::sqrt(k.I_roll_eff * k_r)) * w_r;
    h[0] = M.x, h[1] = M.y, h[2] = M.z;
    return M + M_d;
  }
};

// ------------------------------------------------------------------------------------------------
/// Normal part + Mindlin no-slip tangential spring with Coulomb truncation + rolling part.
/// Tangential: xi (displacement of b relative to a, history[0..2]) is rotated into the tangent
/// plane and advanced by v_t dt; trial force on a F_t = S_t xi + gamma_t v_t; if |F_t| > mu_s F_n
/// the force is scaled to mu_s F_n and the spring is truncated to xi = F_t / S_t (Cundall & Strack
/// 1979), so the spring never stores more than the Coulomb limit.
///
/// Adaptive (Paper 1, Fig. 3): when a side of the pair has an impact law, the contact's E*, G*
/// and beta are set at its first touch from the normal approach speed and kept in the history
/// (slots after the rolling state) until the contact ends, when the history is discarded.
template <class Normal, class Rolling, bool Adaptive = false>
struct ContactLaw
{
  static constexpr int adaptive_slot = 3 + Rolling::history_size;
  static constexpr int history_size = adaptive_slot + (Adaptive ? 3 : 0);

  ContactOptions options;

  ContactConstants constants(const ContactKinematics& k, const PairProperties& p, double* h) const
  {
    if constexpr (Adaptive)
      if (p.adaptive)
      {
        double* a = h + adaptive_slot;
        if (a[0] == 0.0) // first touch: E*, G*, beta of this contact from its impact
        {
          const auto [E, e] = p.impact.at_speed(std::max(-dot(k.v_rel, k.n), 0.0));
          a[0] = 1.0 / (p.fixed_compliance_E + p.adaptive_factor_E / E);
          a[1] = 1.0 / (p.fixed_compliance_G + p.adaptive_factor_G / E);
          a[2] = (*options.beta_table)(e);
        }
        return {a[0], a[1], a[2], std::sqrt(4.0 * a[1] / a[0])};
      }
    return {p.E_star, p.G_star, p.beta, p.sqrt_St_over_Sn};
  }

  ContactResult operator()(const ContactKinematics& k, const PairProperties& p, double* h) const
  {
    const NormalResponse r = Normal::response(k, constants(k, p, h), options);
    const double v_n = dot(k.v_rel, k.n);
    double f_n = r.f_elastic - r.gamma_n * v_n; // approaching: v_n < 0 adds to the repulsion
    if (options.limit_normal_force)
      f_n = std::max(f_n, 0.0);

    const Vec3 v_t = k.v_rel - v_n * k.n;
    Vec3 xi = project_to_tangent_plane({h[0], h[1], h[2]}, k.n) + options.dt * v_t;
    Vec3 f_t = r.S_t * xi + r.gamma_t * v_t;
    const double f_t_max = p.friction * std::abs(f_n);
    const double f_t2 = norm2(f_t);
    if (f_t2 > f_t_max * f_t_max) // sliding (compare squares: no square root while sticking)
    {
      f_t *= f_t_max / std::sqrt(f_t2);
      xi = (1.0 / r.S_t) * f_t;
    }
    h[0] = xi.x, h[1] = xi.y, h[2] = xi.z;

    ContactResult out;
    out.force_on_a = f_t - f_n * k.n;
    out.rolling_torque_on_a = Rolling::torque(k, p, r, options.dt, h + 3, options);
    out.normal_force = f_n;
    return out;
  }
};

/// All law combinations a run can select; chosen once from the input and dispatched with
/// std::visit around whole loops, never per contact.
using ContactModel =
    std::variant<ContactLaw<HertzNormal, NoRolling>, ContactLaw<HertzNormal, ConstantTorqueRolling>,
                 ContactLaw<HertzNormal, EpsdRolling>, ContactLaw<LinearNormal, NoRolling>,
                 ContactLaw<LinearNormal, ConstantTorqueRolling>,
                 ContactLaw<LinearNormal, EpsdRolling>, ContactLaw<HertzNormal, NoRolling, true>,
                 ContactLaw<HertzNormal, ConstantTorqueRolling, true>,
                 ContactLaw<HertzNormal, EpsdRolling, true>>;

enum class NormalModel
{
  hertz,
  linear
};
enum class RollingModel
{
  none,
  constant_torque,
  epsd
};

/// `adaptive`: some material has an impact law (Hertz only; o.beta_table must be set).
ContactModel make_contact_model(NormalModel normal, RollingModel rolling, bool adaptive,
                                const ContactOptions& o);

/// Number of history doubles per contact for the selected model.
int history_size(const ContactModel& m);
} // namespace tuberflow::dem
