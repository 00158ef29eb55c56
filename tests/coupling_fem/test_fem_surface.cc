// The coupled surface of a FEM part (coupling::FemSurface) against deal.II itself: the Lagrange
// products N_ij = l_i(xi) l_j(eta) on the documented support points equal FEFaceValues' shape
// values of the face's dofs at random face points, the positions interpolated from the nodes
// equal deal.II's mapping, the normals dX/dxi x dX/deta point outward, the surface of a free
// part is closed (divergence theorem), and it is the same on every rank. Runs at 1 and 3 ranks.
#include "fem_part_test_utils.h"

#include "fem/fem_case.h"
#include "fem/part_geometry.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace tuberflow::coupling::testing
{
namespace
{
using dealii::Point;
using dealii::Tensor;

constexpr double round_off = 1.0e-12;
constexpr unsigned int random_points_per_face = 5;

/// l_i(x) of the 1D Lagrange basis on `s`.
double lagrange(const std::vector<double>& s, const unsigned int i, const double x)
{
  double l = 1.0;
  for (unsigned int m = 0; m < s.size(); ++m)
    if (m != i)
      l *= (x - s[m]) / (s[i] - s[m]);
  return l;
}

double lagrange_derivative(const std::vector<double>& s, const unsigned int i, const double x)
{
  double d = 0.0;
  for (unsigned int k = 0; k < s.size(); ++k)
    if (k != i)
    {
      double term = 1.0 / (s[i] - s[k]);
      for (unsigned int m = 0; m < s.size(); ++m)
        if (m != i && m != k)
          term *= (x - s[m]) / (s[i] - s[m]);
      d += term;
    }
  return d;
}

/// X(xi, eta) = sum N_ij X_ij and its derivatives on face f.
struct FaceMap
{
  const FemSurface& s;
  std::size_t f;
  Point<3> X(const double xi, const double eta, Tensor<1, 3>* d_xi = nullptr,
             Tensor<1, 3>* d_eta = nullptr) const
  {
    const unsigned int n1 = s.degree + 1;
    Point<3> x;
    for (unsigned int j = 0; j < n1; ++j)
      for (unsigned int i = 0; i < n1; ++i)
      {
        const auto& Xn = s.reference[s.faces[f * s.nodes_per_face() + j * n1 + i]];
        const Tensor<1, 3> node({Xn[0], Xn[1], Xn[2]});
        const double li = lagrange(s.support_points, i, xi), lj = lagrange(s.support_points, j, eta);
        x += li * lj * node;
        if (d_xi)
          *d_xi += lagrange_derivative(s.support_points, i, xi) * lj * node;
        if (d_eta)
          *d_eta += li * lagrange_derivative(s.support_points, j, eta) * node;
      }
    return x;
  }
};

/// The 8 symmetries of the unit square: (a, b) = sigma_k(xi, eta).
Point<2> symmetry(const unsigned int k, const double xi, const double eta)
{
  const double u = (k & 1) ? 1.0 - xi : xi, v = (k & 2) ? 1.0 - eta : eta;
  return (k & 4) ? Point<2>(v, u) : Point<2>(u, v);
}

/// An independent deal.II model of the same part: serial mesh and dofs (the node ids are the x
/// dofs of this numbering, as documented).
struct Reference
{
  Reference(const std::string& text, const unsigned int degree)
    : parameters(fem::CaseParameters::parse(text)), fe(dealii::FE_Q<3>(degree), 3), dofs(tria)
  {
    fem::create_part_mesh(parameters.geometry, tria);
    dofs.distribute_dofs(fe);
  }
  fem::CaseParameters parameters;
  dealii::Triangulation<3> tria;
  dealii::FESystem<3> fe;
  dealii::DoFHandler<3> dofs;
  dealii::MappingQ1<3> mapping;

  /// The boundary face whose x dofs are `ids`.
  std::pair<dealii::DoFHandler<3>::active_cell_iterator, unsigned int>
  face_with(std::vector<std::uint64_t> ids) const
  {
    std::sort(ids.begin(), ids.end());
    std::vector<dealii::types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto& cell : dofs.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
        {
          cell->face(f)->get_dof_indices(face_dofs);
          std::vector<std::uint64_t> x;
          for (unsigned int k = 0; k < face_dofs.size(); ++k)
            if (fe.face_system_to_component_index(k).first == 0)
              x.push_back(face_dofs[k]);
          std::sort(x.begin(), x.end());
          if (x == ids)
            return {cell, f};
        }
    return {dofs.end(), 0};
  }
};

void check_against_deal_ii(const unsigned int degree)
{
  PartSpec spec;
  spec.degree = degree;
  spec.cells_along = 3;
  spec.cells_across = 2;
  const std::string text = part_text(spec);
  const std::string file = write_part_file("surface_q" + std::to_string(degree), text, MPI_COMM_WORLD);
  const auto part = create_fem_part(options(file, {1, 2}), MPI_COMM_WORLD);
  const FemSurface& s = part->surface();
  const Reference ref(text, degree);
  const unsigned int n1 = degree + 1, npf = n1 * n1;

  ASSERT_EQ(s.degree, int(degree));
  ASSERT_EQ(s.support_points.size(), n1);
  for (unsigned int i = 0; i < n1; ++i) // equidistant for p <= 2 (Gauss-Lobatto)
    EXPECT_NEAR(s.support_points[i], double(i) / degree, round_off);
  // Faces of ids 1 (tip, n_y n_z quads) and 2 (sides, 4 n_x n_y... here 2 (n_x n_y + n_x n_z)).
  const unsigned int nx = spec.cells_along, ny = spec.cells_across;
  EXPECT_EQ(s.n_faces(), ny * ny + 4 * nx * ny);
  EXPECT_EQ(s.faces.size(), s.n_faces() * npf);
  EXPECT_TRUE(std::is_sorted(s.node_ids.begin(), s.node_ids.end()));
  EXPECT_EQ(std::set<std::uint64_t>(s.node_ids.begin(), s.node_ids.end()).size(), s.n_nodes());

  std::mt19937 random(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t f = 0; f < s.n_faces(); ++f)
  {
    std::vector<std::uint64_t> ids(npf);
    for (unsigned int k = 0; k < npf; ++k)
      ids[k] = s.node_ids[s.faces[f * npf + k]];
    const auto [cell, face_no] = ref.face_with(ids);
    ASSERT_TRUE(cell != ref.dofs.end()) << "face " << f << " is no face of the mesh";
    EXPECT_EQ(int(cell->face(face_no)->boundary_id()), s.face_boundary_ids[f]);
    const FaceMap map{s, f};

    // Which symmetry takes our (xi, eta) to deal.II's face coordinates: by the four corners.
    const std::vector<Point<2>> corners = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    dealii::FEFaceValues<3> corner_values(ref.mapping, ref.fe, dealii::Quadrature<2>(corners),
                                          dealii::update_quadrature_points);
    unsigned int sigma = 8;
    for (unsigned int k = 0; k < 8 && sigma == 8; ++k)
    {
      std::vector<Point<2>> mapped;
      for (const auto& c : corners)
        mapped.push_back(symmetry(k, c[0], c[1]));
      dealii::FEFaceValues<3> fv(ref.mapping, ref.fe, dealii::Quadrature<2>(mapped),
                                 dealii::update_quadrature_points);
      fv.reinit(cell, face_no);
      bool all = true;
      for (unsigned int c = 0; c < 4; ++c)
        all = all && (fv.quadrature_point(c) - map.X(corners[c][0], corners[c][1])).norm() <
                       round_off * spec.length;
      if (all)
        sigma = k;
    }
    ASSERT_LT(sigma, 8u) << "face " << f << ": no square symmetry maps its corners";

    std::vector<Point<2>> ours, theirs;
    for (unsigned int q = 0; q < random_points_per_face; ++q)
    {
      ours.emplace_back(unit(random), unit(random));
      theirs.push_back(symmetry(sigma, ours.back()[0], ours.back()[1]));
    }
    ours.emplace_back(0.5, 0.5);
    theirs.push_back(symmetry(sigma, 0.5, 0.5));
    dealii::FEFaceValues<3> fv(ref.mapping, ref.fe, dealii::Quadrature<2>(theirs),
                               dealii::update_values | dealii::update_quadrature_points |
                                 dealii::update_normal_vectors);
    fv.reinit(cell, face_no);
    std::vector<dealii::types::global_dof_index> cell_dofs(ref.fe.n_dofs_per_cell());
    cell->get_dof_indices(cell_dofs);
    for (unsigned int q = 0; q < ours.size(); ++q)
    {
      const double xi = ours[q][0], eta = ours[q][1];
      for (unsigned int j = 0; j < n1; ++j)
        for (unsigned int i = 0; i < n1; ++i)
        {
          const std::uint64_t id = ids[j * n1 + i];
          const auto local = std::find(cell_dofs.begin(), cell_dofs.end(), id) - cell_dofs.begin();
          ASSERT_LT(std::size_t(local), cell_dofs.size());
          EXPECT_NEAR(fv.shape_value(local, q),
                      lagrange(s.support_points, i, xi) * lagrange(s.support_points, j, eta),
                      round_off)
            << "face " << f << " node (" << i << ", " << j << ")";
        }
      Tensor<1, 3> d_xi, d_eta;
      const Point<3> X = map.X(xi, eta, &d_xi, &d_eta);
      EXPECT_LT((X - fv.quadrature_point(q)).norm(), round_off * spec.length);
      // Outward: dX/dxi x dX/deta along deal.II's outward normal.
      const Tensor<1, 3> n = dealii::cross_product_3d(d_xi, d_eta);
      EXPECT_LT((n / n.norm() - fv.normal_vector(q)).norm(), round_off) << "face " << f;
    }
  }

  // Identical on every rank.
  std::vector<double> all;
  for (const auto& X : s.reference)
    all.insert(all.end(), X.begin(), X.end());
  for (const auto id : s.node_ids)
    all.push_back(double(id));
  for (const auto k : s.faces)
    all.push_back(k);
  const std::uint64_t h = hash(all);
  EXPECT_EQ(dealii::Utilities::MPI::max(h, MPI_COMM_WORLD), dealii::Utilities::MPI::min(h, MPI_COMM_WORLD));
}
} // namespace

TEST(FemSurface, QuadraticFacesMatchDealIIShapeFunctionsMappingAndNormals) { check_against_deal_ii(2); }
TEST(FemSurface, LinearFacesMatchDealIIShapeFunctionsMappingAndNormals) { check_against_deal_ii(1); }

TEST(FemSurface, FreePartSurfaceIsClosed)
{
  // No clamp: all faces (ids 0, 1, 2) coupled. With outward normals, by the divergence theorem,
  // sum int n dA = 0 and 1/3 sum int X . n dA = volume. Gauss quadrature of order p + 1 is exact
  // for the flat faces (n dA = dX/dxi x dX/deta dxi deta, polynomial of degree 2p - 2 per axis).
  PartSpec spec;
  spec.clamped = "";
  spec.cells_along = 3;
  const auto part = make_part("surface_closed", spec, MPI_COMM_WORLD, {0, 1, 2});
  const FemSurface& s = part->surface();
  const dealii::QGauss<2> gauss(s.degree + 2);
  Tensor<1, 3> area;
  double volume = 0.0;
  for (std::size_t f = 0; f < s.n_faces(); ++f)
  {
    const FaceMap map{s, f};
    for (unsigned int q = 0; q < gauss.size(); ++q)
    {
      Tensor<1, 3> d_xi, d_eta;
      const Point<3> X = map.X(gauss.point(q)[0], gauss.point(q)[1], &d_xi, &d_eta);
      const Tensor<1, 3> n_dA = dealii::cross_product_3d(d_xi, d_eta) * gauss.weight(q);
      area += n_dA;
      volume += X * n_dA / 3.0;
    }
  }
  const double V = spec.length * spec.width * spec.height;
  EXPECT_LT(area.norm(), round_off * spec.width * spec.height);
  EXPECT_NEAR(volume / V, 1.0, round_off);
}
} // namespace tuberflow::coupling::testing
