// Compliant rod belts: rods carried on deformable straps (RodBeltGeometry::carriers).
//
// Eulerian description of the upper strand: the chain sets each rod's place along the strand,
// s_k(t) = phase + V t + k pitch (rigid centre c_k, unit tangent t, unit "up" n of the path), and
// the strap under it sets its height. With the strap's deformed surface projected onto the
// strand plane (station sigma = (x - c_1).t, eta across) and its height w = x.n, the rod's
// station lies in a projected triangle with barycentric coordinates lambda_a (the highest such
// triangle: the strap's top face, which the rods sit on), and
//   w_k      = sum_a lambda_a w_a                               strap top under the rod,
//   offset_k = (w_k - (c_k.n - r_rod)) n                        zero on the undeformed strap,
//   velocity = (sum_a lambda_a n.v_a + (V - sum_a lambda_a t.v_a) dw/dsigma) n,
// the total rate of w along the rod (V: rod speed along the strand; the strap's own axial
// velocity t.v_a carries its shape with it). The rod stays rigid and straight: it translates
// along n only (no tilt across the belt, no axial offset). It lies across the strap's whole
// width, so w_k, dw/dsigma and the strap's velocity are the 3-point Gauss averages over the
// stations eta_j = eta_mid + xi_j b/2 across (RodBeltGeometry::carrier_stations), and its force
// goes to the strap as the matching uniform line load: weight_j of it at station j. (A point
// load on the strap's centre line dented the 10 mm strap locally, a compressed spot that made
// every Newton step of the full model strongly nonlinear and a linearised one unstable.)
#include "dem/solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tuberflow::dem
{
namespace
{
using CarrierIndex = RodBeltGeometry::CarrierIndex;

/// Gauss-Legendre stations across the strap (RodBeltGeometry::carrier_stations): xi of the half
/// width and weights (summing to 1).
constexpr double station_xi[RodBeltGeometry::carrier_stations] = {0.0, -0.77459666924148338,
                                                                  0.77459666924148338};
constexpr double station_weight[RodBeltGeometry::carrier_stations] = {8.0 / 18.0, 5.0 / 18.0,
                                                                      5.0 / 18.0};
/// Widening of a triangle's projected box (CarrierIndex::box), relative to its extent: far above
/// what locate()'s barycentric tolerance (1e-12) lets a point lie outside the triangle, so the
/// box test never rejects a triangle the barycentric test would accept.
constexpr double box_margin = 1e-9;

/// The carrier's rest extent across the strand (eta) and normal to it (w), widened by reach;
/// along the strand its deformed projection decides (a stretched strap reaches farther).
void rest_box(const Wall& carrier, const Vec3& origin, const Vec3& e, const Vec3& n, double reach,
              CarrierIndex& ix)
{
  const MeshGeometry& m = carrier.mesh();
  ix.lo = Vec3{0, 1e300, 1e300}, ix.hi = Vec3{0, -1e300, -1e300};
  for (const Vec3& X : m.body_vertices)
  {
    const Vec3 x = carrier.pose().to_world(X);
    const double eta = dot(x - origin, e), w = dot(x, n);
    ix.lo.y = std::min(ix.lo.y, eta - reach), ix.hi.y = std::max(ix.hi.y, eta + reach);
    ix.lo.z = std::min(ix.lo.z, w - reach), ix.hi.z = std::max(ix.hi.z, w + reach);
  }
  ix.eta_mid = 0.5 * (ix.lo.y + ix.hi.y);
  ix.half_width = 0.5 * (ix.hi.y - ix.lo.y) - reach;
  ix.facing.clear();
  for (std::size_t q = 0; q < m.triangles.size(); ++q)
  {
    const auto& tri = m.triangles[q];
    const Vec3 a = carrier.pose().to_world(m.body_vertices[tri[0]]);
    const Vec3 b = carrier.pose().to_world(m.body_vertices[tri[1]]);
    const Vec3 c = carrier.pose().to_world(m.body_vertices[tri[2]]);
    if (dot(cross(b - a, c - a), n) > 0) // either winding: its projection decides in locate()
      ix.facing.push_back(static_cast<std::int32_t>(q));
  }
}

/// The deformed carrier projected onto the strand plane and binned by station.
void project_and_bin(const MeshGeometry& m, const Vec3& origin, const Vec3& t, const Vec3& e,
                     const Vec3& n, CarrierIndex& ix)
{
  const std::size_t nv = m.vertices.size();
  ix.sigma.resize(nv), ix.eta.resize(nv), ix.w.resize(nv);
  double s_min = 1e300, s_max = -1e300;
  for (std::size_t v = 0; v < nv; ++v)
  {
    const Vec3 d = m.vertices[v] - origin;
    ix.sigma[v] = dot(d, t), ix.eta[v] = dot(d, e), ix.w[v] = dot(m.vertices[v], n);
    s_min = std::min(s_min, ix.sigma[v]), s_max = std::max(s_max, ix.sigma[v]);
  }
  double width = 0;
  for (const std::int32_t q : ix.facing)
  {
    const auto& tri = m.triangles[q];
    const double a = ix.sigma[tri[0]], b = ix.sigma[tri[1]], c = ix.sigma[tri[2]];
    width = std::max(width, std::max({a, b, c}) - std::min({a, b, c}));
  }
  ix.sigma0 = s_min;
  ix.bin = width > 0 ? width : 1.0;
  const std::size_t n_bins = static_cast<std::size_t>((s_max - s_min) / ix.bin) + 1;
  const auto bin_of = [&](double s) {
    return std::min(n_bins - 1, static_cast<std::size_t>(std::max(0.0, (s - s_min) / ix.bin)));
  };
  ix.start.assign(n_bins + 1, 0);
  for (const std::int32_t q : ix.facing)
  {
    const auto& tri = m.triangles[q];
    const double a = ix.sigma[tri[0]], b = ix.sigma[tri[1]], c = ix.sigma[tri[2]];
    for (std::size_t k = bin_of(std::min({a, b, c})); k <= bin_of(std::max({a, b, c})); ++k)
      ++ix.start[k + 1];
  }
  for (std::size_t k = 0; k < n_bins; ++k)
    ix.start[k + 1] += ix.start[k];
  ix.tri.resize(ix.start.back());
  ix.box.resize(4 * ix.tri.size());
  ix.fill.assign(ix.start.begin(), ix.start.end() - 1);
  for (const std::int32_t q : ix.facing)
  {
    const auto& tri = m.triangles[q];
    const double a = ix.sigma[tri[0]], b = ix.sigma[tri[1]], c = ix.sigma[tri[2]];
    const double s_lo = std::min({a, b, c}), s_hi = std::max({a, b, c});
    const double e_lo = std::min({ix.eta[tri[0]], ix.eta[tri[1]], ix.eta[tri[2]]});
    const double e_hi = std::max({ix.eta[tri[0]], ix.eta[tri[1]], ix.eta[tri[2]]});
    const double margin = box_margin * ((s_hi - s_lo) + (e_hi - e_lo));
    for (std::size_t k = bin_of(s_lo); k <= bin_of(s_hi); ++k)
    {
      const std::uint32_t entry = ix.fill[k]++;
      ix.tri[entry] = q;
      double* box = &ix.box[4 * entry];
      box[0] = s_lo - margin, box[1] = s_hi + margin, box[2] = e_lo - margin,
      box[3] = e_hi + margin;
    }
  }
}

struct Station
{
  std::int32_t triangle = -1;
  Vec3 lambda;          ///< barycentric coordinates in the projection
  double w = 0;         ///< strap height there [m]
  double dw_dsigma = 0; ///< its slope along the strand [-]
};

/// For each of the carrier_stations points (sigma, eta[j]) across the strap at one station
/// sigma: the highest projected triangle containing it (triangle -1 if none). One pass over the
/// station's bin serves all points.
void locate(const MeshGeometry& m, const CarrierIndex& ix, double sigma,
            const double (&eta)[RodBeltGeometry::carrier_stations],
            Station (&st)[RodBeltGeometry::carrier_stations])
{
  for (Station& s : st)
    s = Station{};
  const double pos = (sigma - ix.sigma0) / ix.bin;
  if (pos < 0 || pos >= static_cast<double>(ix.start.size() - 1))
    return;
  const std::size_t b = static_cast<std::size_t>(pos);
  constexpr double inside_tolerance = 1e-12; // on an edge shared by two triangles: either
  for (std::uint32_t k = ix.start[b]; k < ix.start[b + 1]; ++k)
  {
    const double* box = &ix.box[4 * k];
    if (sigma < box[0] || sigma > box[1])
      continue; // the triangle's projection lies before or after the station
    const std::int32_t q = ix.tri[k];
    const auto& tri = m.triangles[q];
    const double s0 = ix.sigma[tri[0]], e0 = ix.eta[tri[0]];
    const double s1 = ix.sigma[tri[1]] - s0, e1 = ix.eta[tri[1]] - e0;
    const double s2 = ix.sigma[tri[2]] - s0, e2 = ix.eta[tri[2]] - e0;
    const double det = s1 * e2 - s2 * e1; // twice the signed projected area
    if (std::abs(det) <= 1e-12 * (s1 * s1 + e1 * e1 + s2 * s2 + e2 * e2))
      continue; // a side face, edge-on in the projection
    for (int j = 0; j < RodBeltGeometry::carrier_stations; ++j)
    {
      if (eta[j] < box[2] || eta[j] > box[3])
        continue; // beside this point
      const double ds = sigma - s0, de = eta[j] - e0;
      const double l1 = (ds * e2 - s2 * de) / det, l2 = (s1 * de - ds * e1) / det;
      const double l0 = 1.0 - l1 - l2;
      if (l0 < -inside_tolerance || l1 < -inside_tolerance || l2 < -inside_tolerance)
        continue;
      const double w = l0 * ix.w[tri[0]] + l1 * ix.w[tri[1]] + l2 * ix.w[tri[2]];
      if (st[j].triangle >= 0 && w <= st[j].w)
        continue;
      // d lambda_1 / d sigma = e2 / det, d lambda_2 / d sigma = -e1 / det
      const double w0 = ix.w[tri[0]];
      st[j].triangle = q, st[j].lambda = Vec3{l0, l1, l2}, st[j].w = w;
      st[j].dw_dsigma = ((ix.w[tri[1]] - w0) * e2 - (ix.w[tri[2]] - w0) * e1) / det;
    }
  }
}

/// The strap under a rod lying across it at station sigma: the Gauss averages over the stations
/// across the width of the top's height w, slope dw/dsigma and velocity (normal vn, along the
/// strand vt); `cp` gets the stations' triangles. on_strap = false if a station is off the strap.
struct StrapUnderRod
{
  bool on_strap = true;
  double w = 0, dw_dsigma = 0, vn = 0, vt = 0;
};

StrapUnderRod strap_under_rod(const MeshGeometry& m, const CarrierIndex& ix, double sigma,
                              const Vec3& t, const Vec3& up, RodBeltGeometry::CarrierPoint& cp)
{
  StrapUnderRod r;
  double eta[RodBeltGeometry::carrier_stations];
  for (int a = 0; a < RodBeltGeometry::carrier_stations; ++a)
    eta[a] = ix.eta_mid + station_xi[a] * ix.half_width;
  Station stations[RodBeltGeometry::carrier_stations];
  locate(m, ix, sigma, eta, stations);
  for (int a = 0; a < RodBeltGeometry::carrier_stations; ++a)
  {
    const Station& st = stations[a];
    if (st.triangle < 0)
    {
      r.on_strap = false;
      return r;
    }
    const auto& tri = m.triangles[st.triangle];
    for (int b = 0; b < 3; ++b)
      r.vn += station_weight[a] * st.lambda[b] * dot(m.vertex_velocities[tri[b]], up),
      r.vt += station_weight[a] * st.lambda[b] * dot(m.vertex_velocities[tri[b]], t);
    r.w += station_weight[a] * st.w;
    r.dw_dsigma += station_weight[a] * st.dw_dsigma;
    cp.triangle[a] = st.triangle, cp.bary[a] = st.lambda;
  }
  return r;
}
} // namespace

void DemSolver::carry_rods()
{
  for (Wall& w : walls_)
  {
    auto* belt = std::get_if<RodBeltGeometry>(&w.geometry());
    if (!belt || belt->carriers.empty())
      continue;
    const std::size_t n = static_cast<std::size_t>(belt->n_rods);
    belt->rod_offset.assign(n, Vec3{});
    belt->rod_offset_velocity.assign(n, Vec3{});
    belt->rod_carrier.assign(n, RodBeltGeometry::CarrierPoint{});
    belt->max_offset = 0;
    w.record_mesh_hits = true;
    const ChainPath::Frame f = belt->current_frame();
    const Vec3 origin = belt->path.c1, t = f.u, up = f.m, across = belt->path.plane_normal;
    if (belt->carrier_index.size() != belt->carriers.size())
    {
      belt->carrier_index.assign(belt->carriers.size(), CarrierIndex{});
      for (std::size_t j = 0; j < belt->carriers.size(); ++j)
      {
        const int c = belt->carriers[j];
        if (c < 0 || c >= static_cast<int>(walls_.size()) || !walls_[c].is_mesh())
          throw std::invalid_argument("rod belt '" + w.name() + "': carrier " + std::to_string(c) +
                                      " is not a mesh wall");
        rest_box(walls_[c], origin, across, up, belt->carrier_reach, belt->carrier_index[j]);
      }
    }
    for (std::size_t j = 0; j < belt->carriers.size(); ++j)
      project_and_bin(walls_[belt->carriers[j]].mesh(), origin, t, across, up, belt->carrier_index[j]);
    const double V = belt->moving ? belt->path.speed : 0.0;
    for (std::size_t k = 0; k < n; ++k)
    {
      const double s = belt->path.phase + belt->offset + static_cast<double>(k) * (f.total / belt->n_rods);
      const double s_wrapped = std::fmod(s, f.total);
      if ((s_wrapped < 0 ? s_wrapped + f.total : s_wrapped) >= f.L)
        continue; // not on the upper strand (0 <= s < L): rigid, as the search (walls.cc)
      Vec3 c, tangent;
      belt->path.at(f, s, c, tangent);
      if (dot(tangent, t) < 1.0 - 1e-9) // on a sprocket arc or the lower strand: rigid
        continue;
      for (std::size_t j = 0; j < belt->carriers.size(); ++j)
      {
        const CarrierIndex& ix = belt->carrier_index[j];
        const Vec3 d = c - origin;
        const double eta = dot(d, across), height = dot(c, up);
        if (eta < ix.lo.y || eta > ix.hi.y || height < ix.lo.z || height > ix.hi.z)
          continue;
        const MeshGeometry& m = walls_[belt->carriers[j]].mesh();
        RodBeltGeometry::CarrierPoint cp;
        const StrapUnderRod st = strap_under_rod(m, ix, dot(d, t), t, up, cp);
        if (!st.on_strap)
          continue;
        const double h = st.w - (height - belt->rod_radius);
        if (!(std::abs(h) <= belt->offset_bound))
          throw std::runtime_error(
            "rod belt '" + w.name() + "': rod " + std::to_string(k) + " is displaced by " +
            std::to_string(h) + " m by its carrier '" + walls_[belt->carriers[j]].name() +
            "', more than the offset bound " + std::to_string(belt->offset_bound) +
            " m: raise the bound" +
            (belt->offset_bound_key.empty() ? std::string() : " (" + belt->offset_bound_key + ")") +
            " or stiffen the strap");
        belt->rod_offset[k] = h * up;
        belt->max_offset = std::max(belt->max_offset, std::abs(h));
        belt->rod_offset_velocity[k] = (st.vn + (V - st.vt) * st.dw_dsigma) * up;
        cp.wall = belt->carriers[j];
        belt->rod_carrier[k] = cp;
        break;
      }
    }
  }
}

void DemSolver::hand_rod_hits_to_carriers()
{
  for (Wall& w : walls_)
  {
    const auto* belt = std::get_if<RodBeltGeometry>(&w.geometry());
    if (!belt || belt->carriers.empty())
      continue;
    for (const MeshHit& h : w.mesh_hits)
    {
      const RodBeltGeometry::CarrierPoint& cp = belt->rod_carrier[static_cast<std::size_t>(h.triangle)];
      if (cp.wall < 0) // a rod on a sprocket arc or the return strand: the rigid chain's
        continue;
      Wall& carrier = walls_[static_cast<std::size_t>(cp.wall)];
      MeshGeometry& m = carrier.mesh();
      for (int a = 0; a < RodBeltGeometry::carrier_stations; ++a) // a line load across the strap
      {
        const Vec3 f = station_weight[a] * h.force;
        for (int b = 0; b < 3; ++b)
          m.vertex_forces[m.triangles[cp.triangle[a]][b]] += cp.bary[a][b] * f;
        if (carrier.record_mesh_hits)
          carrier.mesh_hits.push_back({h.particle, cp.triangle[a], cp.bary[a], f});
      }
      carrier.force += h.force;
      for (int d = 0; d < 3; ++d) // the same rounding as the belt's copy (walls.h)
        carrier.force_fixed[d] += std::llround(h.force[d] * Wall::force_fixed_scale);
    }
  }
}
} // namespace tuberflow::dem
