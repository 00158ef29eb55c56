// Coupling interface: boundary-surface export (triangles, positions, velocities, stable ids) and
// point-force import (consistent nodal loads, summed over ranks). Runs at 1 and 2 ranks.
#include "fem/point_loads.h"
#include "fem/surface_mesh.h"
#include "fem_test_utils.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>

#include <set>

namespace tuberflow::fem::testing
{
namespace
{
using dealii::Point;
using dealii::Tensor;

constexpr double round_off = 1.0e-12;

/// u(X) = A X + c, v(X) = const: interpolated exactly by Q2.
class AffineField : public dealii::Function<3>
{
public:
  explicit AffineField(const double scale) : dealii::Function<3>(3), scale_(scale) {}
  double value(const Point<3>& X, const unsigned int c) const override
  {
    const double A[3][3] = {{0.01, 0.02, 0.0}, {-0.02, 0.0, 0.03}, {0.0, 0.01, -0.01}};
    const double shift[3] = {0.1, -0.2, 0.3};
    return scale_ * (A[c][0] * X[0] + A[c][1] * X[1] + A[c][2] * X[2] + shift[c]);
  }

private:
  double scale_;
};

Tensor<1, 3> affine(const Point<3>& X, const double scale)
{
  AffineField f(scale);
  Tensor<1, 3> u;
  for (unsigned int c = 0; c < 3; ++c)
    u[c] = f.value(X, c);
  return u;
}

CantileverSpec box()
{
  CantileverSpec s;
  s.length = 0.4;
  s.cells_along = 4;
  s.cells_across = 2;
  return s;
}
} // namespace

TEST(SurfaceExport, TrianglesCloseTheBodyWithOutwardNormals)
{
  const CantileverSpec spec = box();
  Model model(cantilever_prm(spec), MPI_COMM_WORLD);
  const ElasticSolver& solver = *model.solver;
  VectorType owned = solver.make_vector();
  dealii::VectorTools::interpolate(solver.dof_handler(), AffineField(1.0), owned);
  VectorType u = solver.make_ghosted_vector(), v = solver.make_ghosted_vector();
  u = owned;
  dealii::VectorTools::interpolate(solver.dof_handler(), AffineField(2.0), owned);
  v = owned;

  const SurfaceMesh local = extract_surface(solver, u, v);
  const SurfaceMesh surface = gather_surface(local, MPI_COMM_WORLD);

  // 2 triangles per boundary quad: 2 (n_x n_y + n_y n_z + n_z n_x) quads.
  const unsigned int nx = spec.cells_along, ny = spec.cells_across, nz = spec.cells_across;
  EXPECT_EQ(surface.triangles.size(), 2u * 2u * (nx * ny + ny * nz + nz * nx));
  EXPECT_EQ(surface.vertex_ids.size(),
            (nx + 1) * (ny + 1) * (nz + 1) - (nx - 1) * (ny - 1) * (nz - 1));

  // Closed, outward oriented: sum n dA = 0 and (1/3) sum x . n dA = volume (divergence theorem).
  Tensor<1, 3> area_vector;
  double volume = 0.0;
  for (const auto& t : surface.triangles)
  {
    const Point<3>& a = surface.reference_positions[t[0]];
    const Tensor<1, 3> n_dA =
      0.5 * dealii::cross_product_3d(surface.reference_positions[t[1]] - a,
                                     surface.reference_positions[t[2]] - a);
    area_vector += n_dA;
    volume += 1.0 / 3.0 * (a * n_dA);
  }
  EXPECT_LT(area_vector.norm(), round_off);
  EXPECT_NEAR(volume, spec.length * spec.width * spec.height, round_off);

  // Deformed positions and velocities are the FE fields at the vertices.
  for (std::size_t k = 0; k < surface.vertex_ids.size(); ++k)
  {
    const Point<3>& X = surface.reference_positions[k];
    EXPECT_LT((surface.positions[k] - (X + affine(X, 1.0))).norm(), round_off);
    EXPECT_LT((surface.velocities[k] - affine(X, 2.0)).norm(), round_off);
  }

  // Ids are unique, sorted, identical on every rank and stable between calls.
  EXPECT_TRUE(std::is_sorted(surface.vertex_ids.begin(), surface.vertex_ids.end()));
  EXPECT_EQ(std::set<std::uint64_t>(surface.vertex_ids.begin(), surface.vertex_ids.end()).size(),
            surface.vertex_ids.size());
  const SurfaceMesh again = gather_surface(extract_surface(solver, u, v), MPI_COMM_WORLD);
  EXPECT_EQ(again.vertex_ids, surface.vertex_ids);
  std::uint64_t checksum = 0;
  for (const auto id : surface.vertex_ids)
    checksum = checksum * 31 + id;
  EXPECT_EQ(dealii::Utilities::MPI::max(checksum, MPI_COMM_WORLD),
            dealii::Utilities::MPI::min(checksum, MPI_COMM_WORLD));

  // Filter by boundary id: only the tip face (id 1), ny * nz quads.
  const SurfaceMesh tip = gather_surface(extract_surface(solver, u, v, {1}), MPI_COMM_WORLD);
  EXPECT_EQ(tip.triangles.size(), 2u * ny * nz);
  for (const auto& X : tip.reference_positions)
    EXPECT_NEAR(X[0], spec.length, round_off);
}

TEST(PointForceImport, ForceAndMomentAreConserved)
{
  const CantileverSpec spec = box();
  Model model(cantilever_prm(spec), MPI_COMM_WORLD);
  const ElasticSolver& solver = *model.solver;
  const PointLocator locator(solver);

  // Each rank contributes its own force; the load vector holds the sum over ranks.
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const Point<3> x(0.1234, 0.0111, -0.0222); // inside, not on a node
  const Tensor<1, 3> F({1.0 + rank, -2.0, 3.0});
  VectorType f = solver.make_vector();
  add_point_forces(locator, {{x, F}}, f);

  // sum_i f_i = sum_ranks F per component (partition of unity), and the moment about the origin
  // sum_i X_i x f_i = x x F (Q2 reproduces linear fields).
  VectorType field = solver.make_vector();
  Tensor<1, 3> total_expected;
  for (unsigned int r = 0; r < n_ranks; ++r)
    total_expected += Tensor<1, 3>({1.0 + r, -2.0, 3.0});
  for (unsigned int c = 0; c < 3; ++c)
  {
    dealii::Functions::ConstantFunction<3> e_c(std::vector<double>{c == 0 ? 1.0 : 0.0, c == 1 ? 1.0 : 0.0, c == 2 ? 1.0 : 0.0});
    dealii::VectorTools::interpolate(solver.dof_handler(), e_c, field);
    EXPECT_NEAR(field * f, total_expected[c], round_off);
  }
  // Moment about z: M_z = sum (X f_y - Y f_x): interpolate w(X) = (-Y, X, 0).
  class RotationZ : public dealii::Function<3>
  {
  public:
    RotationZ() : dealii::Function<3>(3) {}
    double value(const Point<3>& X, const unsigned int c) const override
    {
      return c == 0 ? -X[1] : (c == 1 ? X[0] : 0.0);
    }
  };
  dealii::VectorTools::interpolate(solver.dof_handler(), RotationZ(), field);
  EXPECT_NEAR(field * f, x[0] * total_expected[1] - x[1] * total_expected[0], round_off);
}

TEST(PointForceImport, QuadraturePointForcesEqualUniformTraction)
{
  // A uniform traction t on the tip face has the consistent load int_face t . N_i dA
  // = sum_q t w_q J_q N_i(x_q) (exact with 3 x 3 Gauss points for Q2): point forces t w_q J_q
  // at the face quadrature points must give the same load vector and the same solution.
  const CantileverSpec spec = box();
  Model model(cantilever_prm(spec), MPI_COMM_WORLD);
  const ElasticSolver& solver = *model.solver;
  const auto& bc = model.parameters.boundary;

  VectorType f_traction = solver.make_vector();
  solver.assemble_load(Tensor<1, 3>(), bc.traction_ids, bc.traction, f_traction);

  std::vector<PointForce> forces;
  const dealii::QGauss<2> face_quadrature(3);
  dealii::FEFaceValues<3> fe_face(solver.mapping(), solver.dof_handler().get_fe(), face_quadrature,
                                  dealii::update_quadrature_points | dealii::update_JxW_values);
  for (const auto& cell : solver.dof_handler().active_cell_iterators())
    if (cell->is_locally_owned())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == 1)
        {
          fe_face.reinit(cell, f);
          for (unsigned int q = 0; q < face_quadrature.size(); ++q)
            forces.push_back({fe_face.quadrature_point(q), bc.traction * fe_face.JxW(q)});
        }
  VectorType f_points = solver.make_vector();
  add_point_forces(PointLocator(solver), forces, f_points);

  VectorType difference = f_points;
  difference -= f_traction;
  EXPECT_LT(difference.l2_norm(), round_off * f_traction.l2_norm());

  VectorType u_traction = solver.make_vector(), u_points = solver.make_vector();
  model.solver->solve(0.0, 1.0, f_traction, model.dirichlet_values(0.0), u_traction);
  model.solver->solve(0.0, 1.0, f_points, model.dirichlet_values(0.0), u_points);
  u_points -= u_traction;
  EXPECT_LT(u_points.l2_norm(), 1.0e-9 * u_traction.l2_norm());
}

TEST(PointForceImport, ForceOnExportedTriangleUsesItsReferencePoint)
{
  const CantileverSpec spec = box();
  Model model(cantilever_prm(spec), MPI_COMM_WORLD);
  const ElasticSolver& solver = *model.solver;
  const VectorType zero = solver.make_ghosted_vector();
  const SurfaceMesh surface = gather_surface(extract_surface(solver, zero, zero), MPI_COMM_WORLD);
  // Rank 0 applies a force at the centroid of every triangle: total = n_triangles * F.
  const Tensor<1, 3> F({0.0, 0.0, -1.0});
  std::vector<PointForce> forces;
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    for (unsigned int t = 0; t < surface.triangles.size(); ++t)
      forces.push_back({surface.reference_point(t, {{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}}), F});
  VectorType f = solver.make_vector();
  add_point_forces(PointLocator(solver), forces, f);
  VectorType ones = solver.make_vector();
  dealii::VectorTools::interpolate(solver.dof_handler(),
                                   dealii::Functions::ConstantFunction<3>(
                                     std::vector<double>{0.0, 0.0, 1.0}),
                                   ones);
  EXPECT_NEAR(ones * f, -1.0 * surface.triangles.size(), round_off * surface.triangles.size());
}
} // namespace tuberflow::fem::testing
