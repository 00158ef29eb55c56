#pragma once
// A test-only FEM part (plain C++, no deal.II) implementing coupling::FemPart: a flat rectangular
// plate surface of nx x ny faces of degree p in the plane z = z0, outward normal +z (particles
// above), whose nodes are
//   - rigid:   one rigid body of mass M, translating on springs K and dashpots C (per direction);
//   - winkler: independent lumped masses m_a = M w_a on springs k_a = K w_a and dashpots
//              c_a = C w_a (a Winkler foundation), w_a = share of node a in a uniform load
//              (the consistent weights: Q2 corner 1/36, mid-side 1/9, centre 4/9 per face).
// Under the consistent nodal loads of a uniform load F both deflect uniformly by F / K.
//
// Time integration per degree of freedom: Newmark's average acceleration (trapezoidal) rule with
// the load constant over the step (Newmark 1959; Hughes 2000, sec. 9.1):
//   u+ = u + dt v + dt^2/4 (a + a+),  v+ = v + dt/2 (a + a+),  m a = f - c v - k u (at both ends)
// For c = 0 it conserves 1/2 m v^2 + 1/2 k u^2 - f u exactly under a constant f (the work of the
// load is f (u+ - u)), and the load's impulse is f dt: the test can check energy and momentum
// against its own, independent bookkeeping (received_impulse, load_work).
#include "coupling/fem_part.h"

#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace tuberflow::coupling::test
{
struct SpringPlateOptions
{
  int degree = 2;                                  ///< p [-]
  int nx = 2, ny = 2;                              ///< faces along x and y [-]
  double x0 = -0.1, y0 = -0.1, lx = 0.2, ly = 0.2; ///< lower corner and size [m]
  double z0 = 0;                                   ///< plane of the plate [m]
  bool rigid = true;                               ///< rigid body, else Winkler nodes
  double mass = 1;                                 ///< M [kg]
  double stiffness = 1e5;                          ///< K [N/m] per direction
  double damping = 0;                              ///< C [N s/m] per direction
  double time_step = 1e-4;                         ///< dt_FEM [s]
};

class SpringPlatePart final : public FemPart
{
public:
  explicit SpringPlatePart(const SpringPlateOptions& o) : o_(o)
  {
    const int p = o.degree, qx = o.nx * p + 1, qy = o.ny * p + 1;
    s_.degree = p;
    for (int i = 0; i <= p; ++i)
      s_.support_points.push_back(static_cast<double>(i) / p);
    for (int j = 0; j < qy; ++j)
      for (int i = 0; i < qx; ++i)
      {
        s_.node_ids.push_back(static_cast<std::uint64_t>(j * qx + i));
        s_.reference.push_back({o.x0 + o.lx * i / (qx - 1), o.y0 + o.ly * j / (qy - 1), o.z0});
      }
    weight_.assign(s_.n_nodes(), 0.0);
    // 1D consistent weights of a uniform load on an element of degree p (Newton-Cotes for p <= 2).
    std::vector<double> w1 =
        p == 1 ? std::vector<double>{0.5, 0.5} : std::vector<double>{1.0 / 6, 4.0 / 6, 1.0 / 6};
    if (p > 2)
      throw std::invalid_argument("SpringPlatePart: degree <= 2");
    const double faces = static_cast<double>(o.nx) * o.ny;
    for (int ey = 0; ey < o.ny; ++ey)
      for (int ex = 0; ex < o.nx; ++ex)
      {
        for (int j = 0; j <= p; ++j)
          for (int i = 0; i <= p; ++i)
          {
            const int node = (ey * p + j) * qx + ex * p + i;
            s_.faces.push_back(node);
            weight_[node] += w1[i] * w1[j] / faces;
          }
        s_.face_boundary_ids.push_back(0);
      }
    const std::size_t n = o.rigid ? 1 : s_.n_nodes();
    u_.assign(3 * n, 0.0), v_.assign(3 * n, 0.0), a_.assign(3 * n, 0.0);
    f_.assign(3 * s_.n_nodes(), 0.0);
  }

  const FemSurface& surface() const override { return s_; }
  double time() const override { return t_; }
  double time_step() const override { return o_.time_step; }

  void surface_state(std::vector<double>& u, std::vector<double>& v) const override
  {
    u.resize(3 * s_.n_nodes()), v.resize(3 * s_.n_nodes());
    for (std::size_t k = 0; k < s_.n_nodes(); ++k)
      for (int d = 0; d < 3; ++d)
      {
        const std::size_t dof = o_.rigid ? d : 3 * k + d;
        u[3 * k + d] = u_[dof], v[3 * k + d] = v_[dof];
      }
  }
  void surface_displacement(std::vector<double>& u) const override
  {
    u.resize(3 * s_.n_nodes());
    for (std::size_t k = 0; k < s_.n_nodes(); ++k)
      for (int d = 0; d < 3; ++d)
        u[3 * k + d] = u_[o_.rigid ? d : 3 * k + d];
  }
  void set_surface_forces(const std::vector<double>& f) override
  {
    if (f.size() != f_.size())
      throw std::invalid_argument("SpringPlatePart: wrong load size");
    f_ = f;
  }

  void advance() override
  {
    const auto t0 = std::chrono::steady_clock::now();
    const double dt = o_.time_step;
    std::vector<double> load(u_.size(), 0.0);
    for (std::size_t k = 0; k < s_.n_nodes(); ++k)
      for (int d = 0; d < 3; ++d)
        load[o_.rigid ? d : 3 * k + d] += f_[3 * k + d];
    for (std::size_t i = 0; i < u_.size(); ++i)
    {
      const double w = o_.rigid ? 1.0 : weight_[i / 3];
      const double m = o_.mass * w, k = o_.stiffness * w, c = o_.damping * w;
      const double f = load[i];
      const double a0 = (f - c * v_[i] - k * u_[i]) / m; // the new load acts from the step's start
      const double us = u_[i] + dt * v_[i] + 0.25 * dt * dt * a0, vs = v_[i] + 0.5 * dt * a0;
      const double a1 = (f - c * vs - k * us) / (m + 0.5 * dt * c + 0.25 * dt * dt * k);
      const double u1 = us + 0.25 * dt * dt * a1;
      work_ += f * (u1 - u_[i]);
      received_[i % 3] += f * dt;
      u_[i] = u1, v_[i] = vs + 0.5 * dt * a1, a_[i] = a1;
    }
    t_ += dt;
    ++steps_;
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  void save_state() override
  {
    saved_ = {u_, v_, a_, std::vector<double>{t_, work_, received_[0], received_[1], received_[2]}};
  }
  void restore_state() override
  {
    u_ = saved_[0], v_ = saved_[1], a_ = saved_[2];
    t_ = saved_[3][0], work_ = saved_[3][1];
    received_ = {saved_[3][2], saved_[3][3], saved_[3][4]};
  }

  FemEnergies energies() const override
  {
    FemEnergies e;
    for (std::size_t i = 0; i < u_.size(); ++i)
    {
      const double w = o_.rigid ? 1.0 : weight_[i / 3];
      e.kinetic += 0.5 * o_.mass * w * v_[i] * v_[i];
      e.strain += 0.5 * o_.stiffness * w * u_[i] * u_[i];
    }
    return e;
  }
  std::array<double, 3> support_reaction() const override
  {
    std::array<double, 3> r{};
    for (std::size_t i = 0; i < u_.size(); ++i)
    {
      const double w = o_.rigid ? 1.0 : weight_[i / 3];
      r[i % 3] -= o_.stiffness * w * u_[i] + o_.damping * w * v_[i];
    }
    return r;
  }
  FemStepStatistics statistics() const override { return {seconds_, 1, u_.size()}; }
  void write_output() override {}
  void write_checkpoint(const std::string&) const override {}
  void read_checkpoint(const std::string&) override {}

  // Independent bookkeeping of the part (tests).
  std::array<double, 3> received_impulse() const
  {
    return received_;
  }                                          ///< sum of f dt over steps [N s]
  double load_work() const { return work_; } ///< sum of f . du over steps [J]
  long long steps() const { return steps_; }
  const std::vector<double>& weights() const { return weight_; }
  const SpringPlateOptions& options() const { return o_; }

private:
  SpringPlateOptions o_;
  FemSurface s_;
  std::vector<double> weight_, u_, v_, a_, f_;
  std::vector<std::vector<double>> saved_;
  double t_ = 0, work_ = 0, seconds_ = 0;
  std::array<double, 3> received_{};
  long long steps_ = 0;
};
} // namespace tuberflow::coupling::test
