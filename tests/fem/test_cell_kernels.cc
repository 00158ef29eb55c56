// The replicated model's cached cell kernels (fem/cell_kernels.h, ReferenceCellData): the
// neo-Hookean internal force and energy from the reference gradients stored once, against the
// FEValues path of the distributed model (hyperelastic_cell, hyperelastic_cell_energy), and the
// force against the derivative of the energy (f_int = dW/du, central differences). On a
// randomly distorted Q2 mesh (non-affine cells: the Jacobian varies within a cell) at a
// displacement with |Grad u| ~ 0.05, two materials.
#include "fem/cell_kernels.h"
#include "fem/material.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
using namespace dealii;
using tuberflow::fem::Material;

struct DistortedMesh
{
  Triangulation<3> tria;
  FESystem<3> fe;
  MappingQ1<3> mapping;
  DoFHandler<3> dofs;
  QGauss<3> quadrature;
  Material materials[2];
  Vector<double> u;

  explicit DistortedMesh(const unsigned int degree = 2)
      : fe(FE_Q<3>(degree), 3), quadrature(degree + 1)
  {
    GridGenerator::subdivided_hyper_rectangle(tria, {3, 2, 1}, Point<3>(0, 0, 0),
                                              Point<3>(0.3, 0.1, 0.05));
    GridTools::distort_random(0.2, tria, false, 7);
    unsigned int k = 0;
    for (const auto& cell : tria.active_cell_iterators())
      cell->set_material_id(k++ % 2);
    materials[0].youngs_modulus = 1e7;
    materials[0].poisson_ratio = 0.47;
    materials[0].density = 1200;
    materials[1].youngs_modulus = 2e8;
    materials[1].poisson_ratio = 0.3;
    materials[1].density = 7800;
    dofs.reinit(tria);
    dofs.distribute_dofs(fe);
    u.reinit(dofs.n_dofs());
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    for (double& x : u)
      x = 1e-3 * uniform(rng); // |Grad u| ~ 1e-3 m over the 25 mm node spacing: ~0.05
  }
};

/// Cached and FEValues internal force, cell by cell: returns max |difference| / max |f|.
double force_difference(const DistortedMesh& s)
{
  tuberflow::fem::ReferenceCellData data;
  data.reinit(s.dofs, s.mapping, s.quadrature);
  FEValues<3> fe_values(s.mapping, s.fe, s.quadrature, update_gradients | update_JxW_values);
  const unsigned int n = s.fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> dofs(n);
  std::vector<Tensor<2, 3>> grad_u(s.quadrature.size());
  Vector<double> f_values(n), u_cell(n);
  std::vector<double> f_cached(n), u_cached(n);
  tuberflow::fem::HyperelasticScratch scratch;
  const FEValuesExtractors::Vector displacement(0);
  double difference = 0.0, scale = 0.0;
  std::size_t k = 0;
  for (const auto& cell : s.dofs.active_cell_iterators())
  {
    fe_values.reinit(cell);
    fe_values[displacement].get_function_gradients(s.u, grad_u);
    cell->get_dof_indices(dofs);
    for (unsigned int i = 0; i < n; ++i)
      u_cell[i] = u_cached[i] = s.u[dofs[i]];
    const Material& m = s.materials[cell->material_id()];
    EXPECT_TRUE(tuberflow::fem::hyperelastic_cell(fe_values, m, grad_u, u_cell, 0.0, 0.0, 1.0,
                                                  f_values, nullptr, scratch));
    EXPECT_TRUE(
        tuberflow::fem::hyperelastic_cell_force(data, k, m, u_cached.data(), 1.0, f_cached.data()));
    for (unsigned int i = 0; i < n; ++i)
    {
      difference = std::max(difference, std::abs(f_values[i] - f_cached[i]));
      scale = std::max(scale, std::abs(f_values[i]));
    }
    EXPECT_NEAR(tuberflow::fem::hyperelastic_cell_energy(data, k, m, u_cached.data()),
                tuberflow::fem::hyperelastic_cell_energy(fe_values, m, grad_u),
                1e-12 * std::abs(tuberflow::fem::hyperelastic_cell_energy(fe_values, m, grad_u)));
    ++k;
  }
  EXPECT_GT(scale, 0.0);
  return difference / scale;
}
} // namespace

TEST(CachedCellKernels, ForceAndEnergyEqualTheFEValuesPath)
{
  // The same integrals in another order of summation: 1e-12 relative (round-off), for every
  // degree Discretisation/Polynomial degree allows (1..4; the coupled parts use Q2).
  for (unsigned int degree = 1; degree <= 4; ++degree)
  {
    const DistortedMesh s(degree);
    EXPECT_LT(force_difference(s), 1e-12) << "degree " << degree;
  }
}

TEST(CachedCellKernels, ForceIsTheDerivativeOfTheEnergy)
{
  // f_int . v = d/dh W(u + h v) at h = 0 for a random direction v, by central differences
  // (h = 1e-6 of u's scale: truncation ~h^2, round-off ~eps W / h): 1e-6 relative.
  const DistortedMesh s;
  tuberflow::fem::ReferenceCellData data;
  data.reinit(s.dofs, s.mapping, s.quadrature);
  const unsigned int n = data.dofs_per_cell;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Vector<double> v(s.u.size());
  for (double& x : v)
    x = 1e-3 * uniform(rng);
  const auto energy = [&](const double h)
  {
    double W = 0.0;
    std::vector<double> u_cell(n);
    for (std::size_t k = 0; k < data.n_cells(); ++k)
    {
      for (unsigned int i = 0; i < n; ++i)
        u_cell[i] = s.u[data.dofs[k * n + i]] + h * v[data.dofs[k * n + i]];
      W += tuberflow::fem::hyperelastic_cell_energy(data, k, s.materials[data.material[k]],
                                                    u_cell.data());
    }
    return W;
  };
  double work = 0.0; // f_int . v
  std::vector<double> u_cell(n), f_cell(n);
  for (std::size_t k = 0; k < data.n_cells(); ++k)
  {
    for (unsigned int i = 0; i < n; ++i)
      u_cell[i] = s.u[data.dofs[k * n + i]];
    ASSERT_TRUE(tuberflow::fem::hyperelastic_cell_force(data, k, s.materials[data.material[k]],
                                                        u_cell.data(), 1.0, f_cell.data()));
    for (unsigned int i = 0; i < n; ++i)
      work += f_cell[i] * v[data.dofs[k * n + i]];
  }
  constexpr double h = 1e-6;
  const double derivative = (energy(h) - energy(-h)) / (2.0 * h);
  EXPECT_NEAR(derivative, work, 1e-6 * std::abs(work));
}
