#pragma once
// The FEM surface as a DEM wall: a triangle mesh (dem::MeshGeometry, externally driven) whose
// vertices are the surface nodes. Each face of degree p is split into p x p sub-quads of its
// nodes, each sub-quad into two triangles,
//
//   (i, j) (i+1, j) (i+1, j+1)   and   (i, j) (i+1, j+1) (i, j+1)      (1D node indices),
//
// counter-clockwise in (xi, eta), so that (b - a) x (c - a) points along dX/dxi x dX/deta, the
// face's outward normal. Faces share their nodes, so the mesh is watertight where the FEM surface
// is. The DEM's mesh contact is two-sided (the normal is taken from the closest point towards the
// sphere centre, dem/walls.cc); the triangle normal (b - a) x (c - a) is used only for a centre
// exactly on the surface, and then points out of the part, to the particles' side.
//
// For each triangle the face it belongs to and the reference-face coordinates (xi, eta) of its
// three vertices are kept: a contact at barycentric coordinates (b0, b1, b2) on the triangle sits
// at (xi, eta) = sum_k b_k (xi_k, eta_k) of the face, i.e. it is mapped back to the reference
// configuration through the affine map of the sub-triangle (exact for flat faces, the chord of a
// curved Q2 face otherwise).
#include "coupling/fem_part.h"

#include "dem/solver.h"
#include "dem/walls.h"

#include <array>
#include <cstdint>
#include <vector>

namespace tuberflow::coupling
{
struct SurfaceTriangles
{
  dem::MeshGeometry mesh;         ///< vertices = surface nodes (reference), externally driven
  std::vector<std::int32_t> face; ///< per triangle: its FEM face
  std::vector<std::array<double, 6>> face_coords; ///< per triangle: xi0, eta0, xi1, eta1, xi2, eta2
};

/// Checks the surface's own consistency (degree, sizes, node indices); std::invalid_argument.
void check_surface(const FemSurface& s);

/// The triangulation described above (checks the surface first).
SurfaceTriangles triangulate(const FemSurface& s);

/// Start-up check: `wall` must be a mesh wall whose body vertices (its motion's frame, where a
/// wall at rest stands) are the FEM surface's reference nodes (each
/// node has a wall vertex within `tolerance` [m] and vice versa, one to one) and whose triangles
/// cover the same number of triangles. Throws std::invalid_argument naming `key` (the parameter
/// that names the wall), the wall and what does not match.
void check_wall_matches_surface(const dem::Wall& wall, const SurfaceTriangles& surface,
                                double tolerance, const std::string& key);

/// The coupled wall: `declared`'s name, material and motion with the FEM surface as its mesh
/// (vertex k = surface node k), externally driven and recording its contacts (Wall::mesh_hits).
dem::Wall make_coupled_wall(const dem::Wall& declared, const SurfaceTriangles& surface);

/// Tolerance for check_wall_matches_surface: a fraction of the surface's bounding-box diagonal
/// (STL files store single-precision coordinates, ~6e-8 relative).
double matching_tolerance(const FemSurface& s);
constexpr double matching_tolerance_fraction = 1e-5;
} // namespace tuberflow::coupling
