#pragma once
// Element integrals of the elasticity model, shared by the distributed model (ElasticSolver,
// PETSc) and the replicated serial model (ReplicatedElasticSolver): the same equations, written
// once. Equations (elastic_solver.h):
//   M_e,ij = int rho N_i . N_j dV,   K_e,ij = int lambda div N_i div N_j + 2 mu eps(N_i):eps(N_j) dV,
//   f_e,i  = int rho g . N_i dV + int_{Gamma_t} t . N_i dA,
//   neo-Hookean (total Lagrangian): f_int,i = int S : dE_i dV, dE_i = sym(F^T Grad N_i),
//   K_T,ij = int dE_i : CC : dE_j + Grad N_i . (S Grad N_j) dV.
#include "fem/material.h"

#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <set>
#include <vector>

namespace tuberflow::fem
{
/// M_e and K_e of the cell `fe_values` is initialised on (update_values | update_gradients |
/// update_JxW_values), vector-valued FESystem of 3 components.
void linear_cell_matrices(const dealii::FEValues<3>& fe_values, const Material& material,
                          dealii::FullMatrix<double>& mass, dealii::FullMatrix<double>& stiffness);

/// Body force rho g and, on the cell's faces with an id in `traction_ids`, the traction t:
/// f_e (added to `cell_f`). `fe_values` needs update_values | update_JxW_values (only
/// reinitialised if gravity is non-zero), `fe_face_values` the same.
template <typename CellIterator>
void add_cell_load(const CellIterator& cell, dealii::FEValues<3>& fe_values,
                   dealii::FEFaceValues<3>& fe_face_values, double density,
                   const dealii::Tensor<1, 3>& gravity,
                   const std::set<dealii::types::boundary_id>& traction_ids,
                   const dealii::Tensor<1, 3>& traction, dealii::Vector<double>& cell_f)
{
  const auto& fe = fe_values.get_fe();
  const unsigned int n = fe.n_dofs_per_cell();
  if (gravity.norm() > 0.0)
  {
    fe_values.reinit(cell);
    for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
      for (unsigned int i = 0; i < n; ++i)
        cell_f(i) += density * gravity[fe.system_to_component_index(i).first] *
                     fe_values.shape_value(i, q) * fe_values.JxW(q);
  }
  for (const auto f_no : cell->face_indices())
    if (cell->face(f_no)->at_boundary() && traction_ids.count(cell->face(f_no)->boundary_id()) > 0)
    {
      fe_face_values.reinit(cell, f_no);
      for (unsigned int q = 0; q < fe_face_values.n_quadrature_points; ++q)
        for (unsigned int i = 0; i < n; ++i)
          cell_f(i) += traction[fe.system_to_component_index(i).first] *
                       fe_face_values.shape_value(i, q) * fe_face_values.JxW(q);
    }
}

/// Work arrays of hyperelastic_cell() (sized on first use; one per assembly loop).
struct HyperelasticScratch
{
  std::vector<std::array<double, 3>> g;                   ///< grad N_i (of component c_i)
  /// h[c][J][j] = (A[c][c_j] grad N_j)_J, stored per (c, J) contiguous in j so that the
  /// tangent's inner loop over j runs over contiguous arrays (and vectorises)
  std::array<std::array<std::vector<double>, 3>, 3> h;
  std::vector<dealii::SymmetricTensor<2, 3>> eps;
  std::vector<double> N;
  std::vector<unsigned int> component;
  dealii::FullMatrix<double> linear;
  dealii::Vector<double> linear_u;
};

/// One cell of the neo-Hookean model at the displacement gradients `grad_u` (per quadrature
/// point) and cell dof values `u_cell`:
///   cell_force  = c_M M_e u_e + c_D K_0,e u_e + c_int f_int,e(u),
///   cell_matrix = c_M M_e + c_D K_0,e + c_int K_T,e(u)     (if cell_matrix != nullptr).
/// Returns false (and leaves the outputs incomplete) if det F <= 0 at a quadrature point.
bool hyperelastic_cell(const dealii::FEValues<3>& fe_values, const Material& material,
                       const std::vector<dealii::Tensor<2, 3>>& grad_u,
                       const dealii::Vector<double>& u_cell, double c_M, double c_D, double c_int,
                       dealii::Vector<double>& cell_force, dealii::FullMatrix<double>* cell_matrix,
                       HyperelasticScratch& scratch);

/// The reference configuration's quadrature data of every cell, computed once: JxW and the
/// gradients Grad N_a of the scalar base functions (a = 0..26 for Q2) at each quadrature point.
/// The total-Lagrangian internal force and energy need nothing else, and the replicated model
/// evaluates them several times per time step: FEValues::reinit and get_function_gradients for
/// the 81 vector-valued functions cost more than the neo-Hookean law itself. Beside them the
/// scalar mass m_ab = int N_a N_b dV: the consistent mass of each component is rho m, so the
/// inertia of a residual is a dense 27 x 27 product per cell and component (cell_inertia())
/// instead of a product with the assembled matrix, which also stores the zero couplings between
/// components. Memory: n_q n_a 3 + n_a^2 doubles per cell (23 kB for Q2), for the small parts
/// the replicated model is for.
struct ReferenceCellData
{
  unsigned int n_q = 0, n_base = 0, dofs_per_cell = 0;
  /// Of cell dof i of the FESystem: its component c_i and scalar base function a_i.
  std::vector<unsigned int> component, base;
  std::vector<double> JxW;                           ///< [cell][q] [m^3]
  std::vector<double> grad;                          ///< [cell][q][a][J], Grad N_a [1/m]
  std::vector<double> mass;                          ///< [cell][a][b], int N_a N_b dV [m^3]
  std::vector<dealii::types::global_dof_index> dofs; ///< [cell][i]
  std::vector<dealii::types::material_id> material;  ///< [cell]

  /// The data of every active cell of `dof_handler` (one FESystem of 3 equal components).
  void reinit(const dealii::DoFHandler<3>& dof_handler, const dealii::Mapping<3>& mapping,
              const dealii::Quadrature<3>& quadrature);
  std::size_t n_cells() const { return material.size(); }
};

/// c_int f_int,e of cell `cell` at its dof values u_cell (dofs_per_cell values) into f_cell:
/// f_int,i = int P[c_i] . Grad N_{a_i} dV with P = F S and F = I + sum_i u_i e_{c_i} (x) Grad
/// N_{a_i} (the equations of hyperelastic_cell()). Returns false if det F <= 0 somewhere.
bool hyperelastic_cell_force(const ReferenceCellData& data, std::size_t cell,
                             const Material& material, const double* u_cell, double c_int,
                             double* f_cell);
/// f_cell += c_M M_e u_cell, M_e = rho m (x) I the consistent mass of cell `cell` (rho its
/// material's density [kg/m^3]): f_i += c_M rho sum_b m_{a_i b} u_(b, c_i). c_M: the time
/// integrator's coefficient of M [1/s^2], u_cell [m], f_cell [N].
void add_cell_inertia(const ReferenceCellData& data, std::size_t cell, double c_M, double density,
                      const double* u_cell, double* f_cell);
/// int W(F) dV of cell `cell` (NaN if det F <= 0 somewhere), by the cached gradients.
double hyperelastic_cell_energy(const ReferenceCellData& data, std::size_t cell,
                                const Material& material, const double* u_cell);

/// int W(F) dV of one cell (NaN if det F <= 0 somewhere: an inverted element has no energy).
double hyperelastic_cell_energy(const dealii::FEValues<3>& fe_values, const Material& material,
                                const std::vector<dealii::Tensor<2, 3>>& grad_u);
} // namespace tuberflow::fem
