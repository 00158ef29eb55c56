// The replicated model's cached cell kernels (fem/cell_kernels.h, ReferenceCellData): the
// neo-Hookean internal force and energy from the reference gradients stored once, against the
// FEValues path of the distributed model (hyperelastic_cell, hyperelastic_cell_energy), the
// force against the derivative of the energy (f_int = dW/du, central differences), and the
// inertia from the cached scalar mass against the assembled consistent mass. On a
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
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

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

TEST(CachedCellKernels, InertiaIsTheConsistentMassProduct)
{
  // add_cell_inertia (rho m (x) I from the cached scalar m_ab) against M_e u_e with M_e the mass
  // of linear_cell_matrices (assembled dof by dof from FEValues, as the model's mass matrix),
  // cell by cell, at every allowed degree: 1e-12 relative (round-off). Also the total mass:
  // sum of the rigid translation's inertia, 1 . M_e e_x = rho V_e.
  for (unsigned int degree = 1; degree <= 4; ++degree)
  {
    const DistortedMesh s(degree);
    tuberflow::fem::ReferenceCellData data;
    data.reinit(s.dofs, s.mapping, s.quadrature);
    FEValues<3> fe_values(s.mapping, s.fe, s.quadrature,
                          update_values | update_gradients | update_JxW_values);
    const unsigned int n = s.fe.n_dofs_per_cell();
    FullMatrix<double> mass(n, n), stiffness(n, n);
    std::vector<types::global_dof_index> dofs(n);
    Vector<double> u_cell(n), Mu(n);
    constexpr double c_M = 2.5e5; // [1/s^2], a step coefficient 1 / (beta dt^2) of dt ~ 4 ms
    double difference = 0.0, scale = 0.0, mass_x = 0.0, rho_V = 0.0;
    std::size_t k = 0;
    for (const auto& cell : s.dofs.active_cell_iterators())
    {
      fe_values.reinit(cell);
      const Material& m = s.materials[cell->material_id()];
      tuberflow::fem::linear_cell_matrices(fe_values, m, mass, stiffness);
      cell->get_dof_indices(dofs);
      for (unsigned int i = 0; i < n; ++i)
        u_cell[i] = s.u[dofs[i]];
      mass.vmult(Mu, u_cell);
      std::vector<double> f(n, 1.0), e_x(n, 0.0), f_x(n, 0.0); // f starts at 1: it adds
      tuberflow::fem::add_cell_inertia(data, k, c_M, m.density, u_cell.data(), f.data());
      for (unsigned int i = 0; i < n; ++i)
      {
        difference = std::max(difference, std::abs(f[i] - 1.0 - c_M * Mu[i]));
        scale = std::max(scale, std::abs(c_M * Mu[i]));
        e_x[i] = data.component[i] == 0 ? 1.0 : 0.0;
      }
      tuberflow::fem::add_cell_inertia(data, k, 1.0, m.density, e_x.data(), f_x.data());
      for (unsigned int i = 0; i < n; ++i)
        mass_x += f_x[i];
      for (unsigned int q = 0; q < s.quadrature.size(); ++q)
        rho_V += m.density * fe_values.JxW(q);
      ++k;
    }
    EXPECT_GT(scale, 0.0);
    EXPECT_LT(difference / scale, 1e-12) << "degree " << degree;
    EXPECT_NEAR(mass_x, rho_V, 1e-12 * rho_V) << "degree " << degree;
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
