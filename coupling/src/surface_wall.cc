#include "coupling/surface_wall.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace tuberflow::coupling
{
void check_surface(const FemSurface& s)
{
  if (s.degree < 1 || static_cast<int>(s.support_points.size()) != s.degree + 1)
    throw std::invalid_argument("FEM surface: degree " + std::to_string(s.degree) + " with " +
                                std::to_string(s.support_points.size()) +
                                " support points (need degree + 1)");
  if (s.node_ids.size() != s.n_nodes())
    throw std::invalid_argument("FEM surface: " + std::to_string(s.node_ids.size()) +
                                " node ids for " + std::to_string(s.n_nodes()) + " nodes");
  if (s.faces.size() != s.n_faces() * s.nodes_per_face())
    throw std::invalid_argument("FEM surface: " + std::to_string(s.faces.size()) +
                                " face node indices for " + std::to_string(s.n_faces()) +
                                " faces of " + std::to_string(s.nodes_per_face()) + " nodes");
  for (std::int32_t k : s.faces)
    if (k < 0 || static_cast<std::size_t>(k) >= s.n_nodes())
      throw std::invalid_argument("FEM surface: face node index " + std::to_string(k) +
                                  " outside [0, " + std::to_string(s.n_nodes()) + ")");
  if (s.n_faces() == 0)
    throw std::invalid_argument("FEM surface: no faces on the coupled boundary ids");
}

SurfaceTriangles triangulate(const FemSurface& s)
{
  check_surface(s);
  SurfaceTriangles out;
  dem::MeshGeometry& m = out.mesh;
  m.body_vertices.reserve(s.n_nodes());
  for (const auto& X : s.reference)
    m.body_vertices.push_back({X[0], X[1], X[2]});
  m.vertices = m.body_vertices;
  m.vertex_velocities.assign(m.vertices.size(), {});
  m.vertex_forces.assign(m.vertices.size(), {});
  m.externally_driven = true;
  const int q = s.degree + 1;
  const std::size_t npf = s.nodes_per_face();
  const auto& pts = s.support_points;
  for (std::size_t f = 0; f < s.n_faces(); ++f)
  {
    const std::int32_t* nodes = s.faces.data() + f * npf;
    for (int j = 0; j < s.degree; ++j)
      for (int i = 0; i < s.degree; ++i)
      {
        // Corners of the sub-quad, counter-clockwise in (xi, eta): (i,j) (i+1,j) (i+1,j+1) (i,j+1).
        const int ci[4] = {i, i + 1, i + 1, i}, cj[4] = {j, j, j + 1, j + 1};
        constexpr int split[2][3] = {{0, 1, 2}, {0, 2, 3}};
        for (const auto& tri : split)
        {
          std::array<std::int32_t, 3> t{};
          std::array<double, 6> c{};
          for (int k = 0; k < 3; ++k)
          {
            const int a = tri[k];
            t[k] = nodes[cj[a] * q + ci[a]];
            c[2 * k] = pts[ci[a]];
            c[2 * k + 1] = pts[cj[a]];
          }
          m.triangles.push_back(t);
          out.face.push_back(static_cast<std::int32_t>(f));
          out.face_coords.push_back(c);
        }
      }
  }
  return out;
}

double matching_tolerance(const FemSurface& s)
{
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& X : s.reference)
    for (int d = 0; d < 3; ++d)
      lo[d] = std::min(lo[d], X[d]), hi[d] = std::max(hi[d], X[d]);
  double diag2 = 0;
  for (int d = 0; d < 3; ++d)
    diag2 += (hi[d] - lo[d]) * (hi[d] - lo[d]);
  return matching_tolerance_fraction * std::sqrt(diag2);
}

namespace
{
/// Index of `a`'s points in `b` within tol (one to one), -1 where none; by sorting along x.
std::vector<std::int64_t> match_points(const std::vector<dem::Vec3>& a,
                                       const std::vector<dem::Vec3>& b, double tol)
{
  std::vector<std::size_t> order(b.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return b[i].x < b[j].x; });
  std::vector<double> bx(b.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    bx[k] = b[order[k]].x;
  std::vector<std::int64_t> match(a.size(), -1);
  std::vector<char> used(b.size(), 0);
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    auto k =
        static_cast<std::size_t>(std::lower_bound(bx.begin(), bx.end(), a[i].x - tol) - bx.begin());
    for (; k < bx.size() && bx[k] <= a[i].x + tol; ++k)
      if (!used[order[k]] && norm(a[i] - b[order[k]]) <= tol)
      {
        match[i] = static_cast<std::int64_t>(order[k]);
        used[order[k]] = 1;
        break;
      }
  }
  return match;
}

std::string xyz(const dem::Vec3& v)
{
  return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}
} // namespace

void check_wall_matches_surface(const dem::Wall& wall, const SurfaceTriangles& surface, double tol,
                                const std::string& key)
{
  const std::string who = key + " = '" + wall.name() + "'";
  if (!wall.is_mesh())
    throw std::invalid_argument(who + ": the coupled wall must be a mesh wall (type = mesh)");
  const dem::MeshGeometry& w = wall.mesh();
  const dem::MeshGeometry& s = surface.mesh;
  if (w.body_vertices.size() != s.vertices.size() || w.triangles.size() != s.triangles.size())
    throw std::invalid_argument(who + ": the wall has " + std::to_string(w.body_vertices.size()) +
                                " vertices and " + std::to_string(w.triangles.size()) +
                                " triangles, the FEM surface " + std::to_string(s.vertices.size()) +
                                " nodes and " + std::to_string(s.triangles.size()) +
                                " triangles (they must be the same surface)");
  // The wall's body frame is the part's reference configuration (for a wall at rest: where it
  // stands; for a moving wall: where its motion carries both from).
  const std::vector<std::int64_t> m = match_points(s.vertices, w.body_vertices, tol);
  for (std::size_t k = 0; k < m.size(); ++k)
    if (m[k] < 0)
      throw std::invalid_argument(
          who + ": FEM surface node " + std::to_string(k) + " at " + xyz(s.vertices[k]) +
          " m has no wall vertex within " + std::to_string(tol) +
          " m (the wall and the FEM part must be the same surface, in the same place)");
}

dem::Wall make_coupled_wall(const dem::Wall& declared, const SurfaceTriangles& surface)
{
  dem::Wall w(declared.name(), surface.mesh, declared.material(), declared.motion());
  w.mesh().externally_driven = true;
  w.record_mesh_hits = true;
  w.collides = declared.collides; // a rod belt's carrier keeps touching no particle
  return w;
}
} // namespace tuberflow::coupling
