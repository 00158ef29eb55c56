#include "dem/kinematics.h"

#include <cmath>

namespace tuberflow::dem
{
namespace
{
constexpr double pi = 3.14159265358979323846;

/// Applies `seg` for time tau to the pose p (world-frame composition).
Pose advance(const Pose& p, const MotionSegment& seg, double tau)
{
  Pose q = p;
  q.v_c = {};
  q.omega = {};
  switch (seg.type)
  {
    case MotionSegment::Type::rest: break;
    case MotionSegment::Type::translate:
      q.c = p.c + tau * seg.velocity;
      q.v_c = seg.velocity;
      break;
    case MotionSegment::Type::rotate:
    {
      // Axis in world coordinates at the segment start; x' = R_theta (x - a) + a.
      const Vec3 a = p.to_world(seg.axis_point);
      const Vec3 dir = normalized(p.R * seg.axis);
      const Mat3 Rt = rotation_matrix(dir, seg.angular_speed * tau);
      q.R = Rt * p.R;
      q.c = Rt * (p.c - a) + a;
      q.omega = seg.angular_speed * dir;
      q.v_c = cross(q.omega, q.c - a);
      break;
    }
  }
  return q;
}
} // namespace

ChainPath::Frame ChainPath::frame() const
{
  Frame f;
  f.L = norm(c2 - c1);
  f.u = (1.0 / f.L) * (c2 - c1);
  f.m = normalized(cross(plane_normal, f.u)); // "up" in the chain plane
  f.total = length();
  f.arc = pi * radius;
  return f;
}

double ChainPath::length() const { return 2.0 * norm(c2 - c1) + 2.0 * pi * radius; }

void ChainPath::at(const Frame& f, double s, Vec3& point, Vec3& tangent) const
{
  const double L = f.L;
  const Vec3& u = f.u;
  const Vec3& m = f.m;
  s = std::fmod(s, f.total);
  if (s < 0)
    s += f.total;
  const double arc = f.arc;
  if (s < L) // upper strand c1 -> c2
  {
    point = c1 + radius * m + s * u;
    tangent = u;
  }
  else if (s < L + arc) // around c2
  {
    const double phi = (s - L) / radius;
    point = c2 + radius * (std::cos(phi) * m + std::sin(phi) * u);
    tangent = -std::sin(phi) * m + std::cos(phi) * u;
  }
  else if (s < 2 * L + arc) // lower strand c2 -> c1
  {
    point = c2 - radius * m - (s - L - arc) * u;
    tangent = -u;
  }
  else // around c1
  {
    const double phi = (s - 2 * L - arc) / radius;
    point = c1 + radius * (-std::cos(phi) * m - std::sin(phi) * u);
    tangent = std::sin(phi) * m - std::cos(phi) * u;
  }
}

Vec3 ChainPath::angular_velocity(const Frame& f, double s) const
{
  const double L = f.L;
  s = std::fmod(s, f.total);
  if (s < 0)
    s += f.total;
  const bool on_arc = (s >= L && s < L + pi * radius) || s >= 2 * L + pi * radius;
  return on_arc ? (-speed / radius) * plane_normal : Vec3{};
}

void ChainPath::project(const Frame& f, const Vec3& x, double& s, double& distance) const
{
  // In-plane coordinates: a along c1 -> c2, b "up" (m), origin c1.
  const double L = f.L;
  const Vec3& u = f.u;
  const Vec3& m = f.m;
  const Vec3 r = x - c1;
  const double a = dot(r, u), b = dot(r, m);
  const double arc = f.arc;
  if (a >= 0 && a <= L)
  {
    s = b >= 0 ? a : L + arc + (L - a); // upper strand runs c1 -> c2, lower c2 -> c1
    distance = std::abs(b) - radius;
  }
  else if (a > L) // around c2: point = c2 + R (cos(phi) m + sin(phi) u), phi in [0, pi]
  {
    const double phi = std::atan2(a - L, b);
    s = L + radius * phi;
    distance = std::hypot(a - L, b) - radius;
  }
  else // around c1: point = c1 + R (-cos(phi) m - sin(phi) u), phi in [0, pi]
  {
    const double phi = std::atan2(-a, -b);
    s = 2 * L + arc + radius * phi;
    distance = std::hypot(a, b) - radius;
  }
}

Pose Kinematics::motion_at(double t) const
{
  Pose p;
  const double tau = t - start_time;
  switch (type)
  {
    case Type::fixed: return p;
    case Type::chain:
    {
      Vec3 x0, x, tan;
      chain.at(chain.phase, x0, tan);
      chain.at(chain.phase + chain.speed * std::max(tau, 0.0), x, tan);
      p.c = x - x0;
      p.v_c = tau >= 0 ? chain.speed * tan : Vec3{};
      return p;
    }
    case Type::sequence:
    {
      if (tau <= 0 || segments.empty())
        return p;
      double period = 0;
      for (const auto& s : segments)
        period += s.duration;
      double remaining = tau;
      if (cyclic && std::isfinite(period) && period > 0)
      {
        // Whole cycles compose to a fixed rigid map x -> R_c x + c_c; n of them are applied by
        // binary powering (O(log n) compositions per call, however long the run).
        const double n = std::floor(remaining / period);
        remaining -= n * period;
        Pose cycle;
        for (const auto& s : segments)
          cycle = advance(cycle, s, s.duration);
        for (auto k = static_cast<unsigned long long>(n); k > 0; k >>= 1)
        {
          if (k & 1ULL) // p <- cycle o p
          {
            p.R = cycle.R * p.R;
            p.c = cycle.R * p.c + cycle.c;
          }
          cycle.c = cycle.R * cycle.c + cycle.c; // cycle <- cycle o cycle
          cycle.R = cycle.R * cycle.R;
        }
      }
      for (std::size_t k = 0; k < segments.size(); ++k)
      {
        const auto& s = segments[k];
        if (remaining < s.duration) // an infinite duration always ends here
          return advance(p, s, remaining);
        p = advance(p, s, s.duration);
        remaining -= s.duration;
      }
      p.v_c = {}, p.omega = {}; // all segments done: the part rests at its final pose
      return p;
    }
  }
  return p;
}

Pose Kinematics::at(double t) const
{
  Pose p = motion_at(t);
  if (!placed)
    return p;
  // x = R_m (R_0 X + c_0) + c_m: the body origin sits at R_m c_0 + c_m and moves with the
  // motion's velocity field there, v_c + omega x (R_m c_0).
  const Vec3 arm = p.R * placement_c;
  p.R = p.R * placement_R;
  p.c = arm + p.c;
  p.v_c = p.v_c + cross(p.omega, arm);
  return p;
}
} // namespace tuberflow::dem
