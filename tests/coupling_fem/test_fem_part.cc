// The step-wise FEM part of the coupling (coupling::FemPart) through its interface: support
// reaction against the applied forces, energy conservation and the work of the surface forces,
// the fast (direct, modal) paths against the CG + AMG path, save/restore and checkpoints
// bitwise, rigid motion of the clamp, output, bad input. Serial (1 rank); the rank tests are in
// test_fem_part_ranks.cc.
#include "fem_part_test_utils.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace tuberflow::coupling::testing
{
namespace
{
/// Surface displacement (3 per node) of `part` after each of `n` steps.
std::vector<std::vector<double>> run(FemPart& part, const unsigned int n)
{
  std::vector<std::vector<double>> history;
  std::vector<double> u, v;
  for (unsigned int k = 0; k < n; ++k)
  {
    part.advance();
    part.surface_state(u, v);
    history.push_back(u);
    history.back().insert(history.back().end(), v.begin(), v.end());
  }
  return history;
}

double total(const FemEnergies& e) { return e.kinetic + e.strain; }

/// A tip load of 5 % of the static capacity scale E I / L^2 (deflection ~ 1e-2 L).
std::array<double, 3> tip_load(const PartSpec& s)
{
  const double EI = s.youngs_modulus * s.width * std::pow(s.height, 3) / 12.0;
  return {{0.2 * EI / (s.length * s.length) * 0.05, 0.0, -EI / (s.length * s.length) * 0.05}};
}
} // namespace

TEST(FemPart, StatisticsCountTheDofs)
{
  PartSpec spec;
  const auto part = make_part("stats", spec, MPI_COMM_SELF);
  // Q2: (2 n + 1) nodes per axis, 3 dofs per node.
  const unsigned int nx = 2 * spec.cells_along + 1, ny = 2 * spec.cells_across + 1;
  EXPECT_EQ(part->statistics().dofs, 3ull * nx * ny * ny);
  EXPECT_DOUBLE_EQ(part->time(), 0.0);
  EXPECT_DOUBLE_EQ(part->time_step(), spec.time_step);
}

TEST(FemPart, StaticLoadGivesReactionMinusAppliedForce)
{
  // Static equilibrium: the clamp carries the whole load, sum r = -sum F, with r = f_int(u) - f
  // at the Dirichlet dofs (linear and neo-Hookean, direct and iterative; the modal model's
  // reaction carries its truncation error, see ModalReductionErrorAgainstTheFullModel).
  constexpr double tolerance = 1.0e-9;
  for (const std::string solver : {"direct", "iterative"})
    for (const std::string model : {"linear", "neo-Hookean"})
    {
      PartSpec spec;
      spec.scheme = "static";
      spec.solver = solver;
      spec.model = model;
      const auto part = make_part("static_" + solver + "_" + model, spec, MPI_COMM_SELF);
      const std::array<double, 3> F = tip_load(spec);
      part->set_surface_forces(surface_load(part->surface(), F, spec.length));
      part->advance();
      const std::array<double, 3> R = part->support_reaction();
      const double scale = std::hypot(F[0], F[2]);
      for (unsigned int c = 0; c < 3; ++c)
        EXPECT_NEAR(R[c], -F[c], tolerance * scale) << solver << " " << model << " component " << c;
      EXPECT_GT(part->energies().strain, 0.0);
      EXPECT_EQ(part->energies().kinetic, 0.0);
    }
}

TEST(FemPart, UndampedNewmarkConservesEnergyAndBalancesTheWork)
{
  // Newmark's average acceleration rule for an undamped linear system satisfies exactly
  //   E_{n+1} - E_n = (u_{n+1} - u_n) . (f_n + f_{n+1}) / 2
  // (Hughes 1987, sec. 9.1.3), f_n the load the state at t_n is in balance with. Surface forces
  // set before a step act from then on, so the first loaded step has f_n = 0, f_{n+1} = F (half
  // the work F . du), the next ones F . du, the first released step F . du / 2, and afterwards E
  // is constant. The forces act on the surface nodes only: F . du is computed from
  // surface_state().
  constexpr double tolerance = 1.0e-6;
  for (const std::string solver : {"direct", "modal"})
  {
    PartSpec spec;
    spec.solver = solver;
    const auto part = make_part("energy_" + solver, spec, MPI_COMM_SELF);
    const std::vector<double> f = surface_load(part->surface(), tip_load(spec), spec.length);
    const auto work = [&](const std::vector<double>& from, const std::vector<double>& to) {
      double w = 0.0;
      for (std::size_t i = 0; i < f.size(); ++i)
        w += f[i] * (to[i] - from[i]);
      return w;
    };
    std::vector<double> u0, u1, u5, u6, v;
    part->surface_state(u0, v);
    const double E0 = total(part->energies());
    part->set_surface_forces(f);
    part->advance();
    part->surface_state(u1, v);
    for (unsigned int k = 1; k < 5; ++k)
      part->advance();
    part->surface_state(u5, v);
    const double E5 = total(part->energies());
    const double W5 = work(u0, u5) - 0.5 * work(u0, u1);
    ASSERT_GT(W5, 0.0);
    EXPECT_NEAR((E5 - E0) / W5, 1.0, tolerance) << solver;

    part->set_surface_forces(std::vector<double>(f.size(), 0.0));
    part->advance();
    part->surface_state(u6, v);
    const double E6 = total(part->energies());
    EXPECT_NEAR((E6 - E5) / (0.5 * work(u5, u6)), 1.0, tolerance) << solver;
    double drift = 0.0;
    for (unsigned int k = 0; k < 40; ++k)
    {
      part->advance();
      drift = std::max(drift, std::abs(total(part->energies()) / E6 - 1.0));
    }
    std::cout << solver << ": (E5 - E0) / work - 1 = " << (E5 - E0) / W5 - 1.0
              << ", free vibration |E / E6 - 1| <= " << drift << " over 40 steps" << std::endl;
    EXPECT_LT(drift, tolerance) << solver;
  }
}

TEST(FemPart, DirectPathEqualsCgAmgPath)
{
  // The replicated direct path and the distributed CG + GAMG path solve the same equations:
  // linear (one solve per step) and neo-Hookean (modified vs full Newton), generalised-alpha,
  // equal to the solver tolerances (CG and Newton 1e-12; condition number ~1e5).
  constexpr double tolerance = 1.0e-7;
  for (const std::string model : {"linear", "neo-Hookean"})
  {
    PartSpec spec;
    spec.model = model;
    spec.scheme = "generalized alpha";
    spec.solver = "direct";
    const auto direct = make_part("fast_direct_" + model, spec, MPI_COMM_SELF);
    spec.solver = "iterative";
    const auto iterative = make_part("fast_iterative_" + model, spec, MPI_COMM_SELF);
    std::array<double, 3> F = tip_load(spec);
    for (double& c : F)
      c *= 20.0; // deflection ~ 0.1 L: the neo-Hookean model is nonlinear here
    const std::vector<double> f = surface_load(direct->surface(), F, spec.length);
    direct->set_surface_forces(f);
    iterative->set_surface_forces(f);
    const auto a = run(*direct, 10), b = run(*iterative, 10);
    double error = 0.0, scale = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
    {
      error = std::max(error, max_abs_difference(a[k], b[k]));
      scale = std::max(scale, max_abs(b[k]));
    }
    std::cout << model << ": direct vs CG + AMG, max |du| / max |u| = " << error / scale
              << std::endl;
    EXPECT_LT(error, tolerance * scale) << model;
    const auto Ra = direct->support_reaction(), Rb = iterative->support_reaction();
    for (unsigned int c = 0; c < 3; ++c)
      EXPECT_NEAR(Ra[c], Rb[c], tolerance * std::hypot(F[0], F[2])) << model;
  }
}

TEST(FemPart, ModifiedNewtonFollowsFullNewtonUnderAMovingLoad)
{
  // The rig's pre-tensioned neo-Hookean strap (inputs/paper1/belt_strap.prm: 999 unknowns, 3 kN,
  // sagged under its weight) at the coupled rig's FEM step, 2 ms, under 300 N that move along
  // its top face at 1 m/s, the belt speed (a heap of tubers riding on it), for 0.2 s. Modified
  // Newton (the file's Tangent update contraction, 0.25: the kept tangent judged by its energy
  // norm, fem/newton_solver.h) against full Newton (0), both at tol_R = tol_u = 1e-8: max |u_mod
  // - u_full| <= 1e-6 of max |u|. Measured 1.1e-8; the difference follows the tolerances (9.9e-8
  // at 1e-7, 9.3e-7 at 1e-6), as it must if both converge to the same steps. The factorisations
  // are printed, not tested (a cost).
  constexpr unsigned int steps = 100;
  constexpr double dt = 2.0e-3, load = 300.0, speed = 1.0, x_start = 0.3, half_width = 0.05;
  std::ifstream in(std::string(TUBERFLOW_SOURCE_DIR) + "/inputs/paper1/belt_strap.prm");
  std::stringstream strap;
  strap << in.rdbuf();
  ASSERT_FALSE(strap.str().empty());
  const std::string tolerances = "subsection Nonlinear solver\n set Residual tolerance = 1e-8\n"
                                 " set Increment tolerance = 1e-8\nend\n";
  const auto make = [&](const std::string& name, const std::string& extra)
  {
    const std::string file =
        write_part_file(name, strap.str() + tolerances + extra, MPI_COMM_WORLD);
    FemPartOptions o = options(file, {2});
    o.time_step = dt;
    return create_fem_part(o, MPI_COMM_SELF);
  };
  const auto modified = make("strap_modified", "");
  const auto full =
      make("strap_full", "subsection Nonlinear solver\n set Tangent update contraction = 0\nend\n");
  const FemSurface& surface = modified->surface();
  const auto moving_load = [&](const double t) { // on the top-face nodes near x_c(t)
    std::vector<double> f(3 * surface.n_nodes(), 0.0);
    std::vector<std::size_t> loaded;
    for (std::size_t k = 0; k < surface.n_nodes(); ++k)
      if (std::abs(surface.reference[k][0] - (x_start + speed * t)) <= half_width &&
          std::abs(surface.reference[k][2]) < 1e-9)
        loaded.push_back(k);
    EXPECT_FALSE(loaded.empty()) << "t = " << t;
    for (const std::size_t k : loaded)
      f[3 * k + 2] = -load / static_cast<double>(loaded.size());
    return f;
  };
  const unsigned long long start_modified = modified->statistics().factorisations,
                           start_full = full->statistics().factorisations;
  double difference = 0.0, scale = 0.0;
  std::vector<double> u_modified, u_full;
  for (unsigned int n = 0; n < steps; ++n)
  {
    const std::vector<double> f = moving_load(n * dt);
    for (FemPart* part : {modified.get(), full.get()})
    {
      part->set_surface_forces(f);
      part->advance();
    }
    modified->surface_displacement(u_modified);
    full->surface_displacement(u_full);
    difference = std::max(difference, max_abs_difference(u_modified, u_full));
    scale = std::max(scale, max_abs(u_full));
  }
  std::cout << "strap, " << steps << " steps: factorisations "
            << modified->statistics().factorisations - start_modified << " (modified Newton), "
            << full->statistics().factorisations - start_full
            << " (full Newton); max |u_mod - u_full| / max |u| = " << difference / scale
            << std::endl;
  EXPECT_LE(difference, 1e-6 * scale);
}

TEST(FemPart, SaveRestoreReproducesTheNextStepsBitwise)
{
  // The iterated scheme repeats a window from a saved state: the repeat must be bitwise the
  // first run. Neo-Hookean with full Newton (Tangent update contraction = 0) refactorises the
  // tangent in every iteration, so restore_state() must restore the factor, too.
  struct Case
  {
    std::string solver, model, extra;
  };
  const std::vector<Case> cases = {
    {"direct", "linear", ""},
    {"modal", "linear", ""},
    {"iterative", "linear", ""},
    {"direct", "neo-Hookean", "subsection Nonlinear solver\n set Tangent update contraction = 0\nend\n"},
    {"direct", "neo-Hookean", ""}};
  for (const Case& c : cases)
  {
    PartSpec spec;
    spec.solver = c.solver;
    spec.model = c.model;
    spec.scheme = "generalized alpha";
    spec.extra = c.extra;
    const auto part = make_part("restore_" + c.solver + c.model, spec, MPI_COMM_SELF);
    std::array<double, 3> F = tip_load(spec);
    for (double& x : F)
      x *= 20.0;
    const std::vector<double> f = surface_load(part->surface(), F, spec.length);
    part->set_surface_forces(f);
    run(*part, 2);
    part->save_state();
    std::vector<double> f2 = f;
    for (double& x : f2)
      x *= -0.5;
    part->set_surface_forces(f2);
    const auto first = run(*part, 3);
    const FemEnergies e_first = part->energies();
    part->restore_state();
    part->set_surface_forces(f2);
    const auto second = run(*part, 3);
    for (std::size_t k = 0; k < first.size(); ++k)
      EXPECT_TRUE(bitwise_equal(first[k], second[k])) << c.solver << " " << c.model << " step " << k;
    EXPECT_EQ(e_first.strain, part->energies().strain);
    EXPECT_EQ(e_first.kinetic, part->energies().kinetic);
  }
}

TEST(FemPart, CheckpointRestartIsBitwise)
{
  for (const std::string solver : {"direct", "modal", "iterative"})
    for (const std::string model : {"linear", "neo-Hookean"})
    {
      if (solver == "modal" && model != "linear")
        continue;
      PartSpec spec;
      spec.solver = solver;
      spec.model = model;
      spec.scheme = "generalized alpha";
      const std::string name = "checkpoint_" + solver + "_" + model;
      const auto part = make_part(name, spec, MPI_COMM_SELF);
      std::array<double, 3> F = tip_load(spec);
      for (double& x : F)
        x *= 20.0;
      const std::vector<double> f = surface_load(part->surface(), F, spec.length);
      part->set_surface_forces(f);
      run(*part, 3);
      const std::string file = std::string(TUBERFLOW_COUPLING_FEM_WORK_DIR) + "/" + name + ".ckpt";
      part->write_checkpoint(file);
      const auto continued = run(*part, 3);

      const auto restarted_part = make_part(name, spec, MPI_COMM_SELF);
      restarted_part->read_checkpoint(file);
      EXPECT_EQ(restarted_part->time(), 3 * spec.time_step);
      const auto restarted = run(*restarted_part, 3);
      for (std::size_t k = 0; k < continued.size(); ++k)
        EXPECT_TRUE(bitwise_equal(continued[k], restarted[k])) << solver << " " << model << " step " << k;
    }
}

TEST(FemPart, ModalReductionErrorAgainstTheFullModel)
{
  // A suddenly applied tip load (all modes excited), Newmark, 60 steps (3 periods of the first
  // mode): surface displacement of the modal model against the full (direct) model, and the
  // support reaction at the end relative to the load (the modal model's reaction is its momentum
  // balance). The error is the modal truncation (the load's part orthogonal to the k modes).
  // Measured (see the printout): displacement 8.0e-3 at k = 4, 1.3e-3 at k = 12; reaction
  // 4.5e-2 and 2.2e-3. The tolerances below are ~2.5x that, and the errors must fall with k.
  PartSpec spec;
  spec.cells_along = 8;
  spec.solver = "direct";
  const auto full = make_part("modal_full", spec, MPI_COMM_SELF);
  const std::array<double, 3> F = tip_load(spec);
  const std::vector<double> f = surface_load(full->surface(), F, spec.length);
  full->set_surface_forces(f);
  const auto reference = run(*full, 60);
  const std::array<double, 3> R_full = full->support_reaction();
  double scale = 0.0;
  for (const auto& u : reference)
    scale = std::max(scale, max_abs(std::vector<double>(u.begin(), u.begin() + u.size() / 2)));
  struct Errors
  {
    double displacement, reaction;
  };
  const auto error_with = [&](const unsigned int modes) {
    PartSpec modal = spec;
    modal.solver = "modal";
    modal.modes = modes;
    const auto part = make_part("modal_" + std::to_string(modes), modal, MPI_COMM_SELF);
    part->set_surface_forces(f);
    const auto history = run(*part, 60);
    double error = 0.0;
    for (std::size_t k = 0; k < history.size(); ++k)
      for (std::size_t i = 0; i < history[k].size() / 2; ++i) // displacements
        error = std::max(error, std::abs(history[k][i] - reference[k][i]));
    const std::array<double, 3> R = part->support_reaction();
    const double dR = std::hypot(R[0] - R_full[0], R[1] - R_full[1], R[2] - R_full[2]);
    return Errors{error / scale, dR / std::hypot(F[0], F[1], F[2])};
  };
  const Errors e4 = error_with(4), e12 = error_with(12);
  std::cout << "modal reduction, max |u_modal - u_full| / max |u_full|: k = 4: " << e4.displacement
            << ", k = 12: " << e12.displacement << "; |R_modal - R_full| / |F| at the end: k = 4: "
            << e4.reaction << ", k = 12: " << e12.reaction << std::endl;
  EXPECT_LT(e4.displacement, 2.0e-2);
  EXPECT_LT(e12.displacement, 4.0e-3);
  EXPECT_LT(e12.displacement, e4.displacement);
  EXPECT_LT(e4.reaction, 0.1);
  EXPECT_LT(e12.reaction, 5.0e-3);
  EXPECT_LT(e12.reaction, e4.reaction);
}

TEST(FemPart, ClampMotionIsTheSameOnEveryPath)
{
  // A moving clamp without loads, static scheme. The static response to the clamp's data is in
  // the span of the modal model's static modes S: modal = direct to round-off; the CG + AMG path
  // = direct to the CG tolerance.
  PartSpec spec;
  spec.scheme = "static";
  const auto motion = [](const double t) {
    RigidMotion m;
    const double theta = 0.01 * t / 5.0e-3; // small rotation about y through the root
    m.rotation = {{std::cos(theta), 0, std::sin(theta), 0, 1, 0, -std::sin(theta), 0, std::cos(theta)}};
    m.translation = {{1e-3 * t, 2e-3 * t, 0.0}};
    return m;
  };
  std::vector<std::vector<double>> results;
  for (const std::string solver : {"direct", "modal", "iterative"})
  {
    spec.solver = solver;
    const std::string file = write_part_file("clamp_motion_" + solver, part_text(spec), MPI_COMM_WORLD);
    FemPartOptions o = options(file, {1, 2});
    o.boundary_motion = motion;
    const auto part = create_fem_part(o, MPI_COMM_SELF);
    results.push_back(run(*part, 3).back());
  }
  const double scale = max_abs(results[0]);
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(max_abs_difference(results[0], results[1]), 1e-10 * scale) << "modal";
  EXPECT_LT(max_abs_difference(results[0], results[2]), 1e-8 * scale) << "iterative";
}

TEST(FemPart, NeoHookeanClampRotationIsRigid)
{
  // The clamp turns the unloaded part by 90 degrees in 10 quasi-static steps: the neo-Hookean
  // part follows rigidly (every node at R X + ... to the Newton tolerance, no strain energy).
  // The linear model cannot (its strain of a rotation is (cos(theta) - 1)), as documented.
  PartSpec spec;
  spec.scheme = "static";
  spec.model = "neo-Hookean";
  spec.newton_tolerance = 1e-10;
  const double omega = M_PI / 2.0 / (10 * spec.time_step);
  const auto motion = [omega](const double t) {
    RigidMotion m;
    const double c = std::cos(omega * t), s = std::sin(omega * t);
    m.rotation = {{c, 0, s, 0, 1, 0, -s, 0, c}}; // about y through the pivot
    m.pivot = {{0.0, 0.0, 0.0}};
    m.omega = {{0.0, omega, 0.0}};
    return m;
  };
  const std::string file = write_part_file("rotation", part_text(spec), MPI_COMM_WORLD);
  FemPartOptions o = options(file, {1, 2});
  o.boundary_motion = motion;
  const auto part = create_fem_part(o, MPI_COMM_SELF);
  for (unsigned int k = 0; k < 10; ++k)
    part->advance();
  std::vector<double> u, v;
  part->surface_state(u, v);
  const FemSurface& s = part->surface();
  const RigidMotion m = motion(part->time());
  double error = 0.0;
  for (std::size_t n = 0; n < s.n_nodes(); ++n)
  {
    const auto& X = s.reference[n];
    for (unsigned int c = 0; c < 3; ++c)
    {
      const double x = m.rotation[3 * c] * X[0] + m.rotation[3 * c + 1] * X[1] + m.rotation[3 * c + 2] * X[2];
      error = std::max(error, std::abs(X[c] + u[3 * n + c] - x));
    }
  }
  const double mu = spec.youngs_modulus / (2 * (1 + spec.poisson_ratio));
  const double volume = spec.length * spec.width * spec.height;
  std::cout << "neo-Hookean 90 degree clamp rotation: max |x - R X| / L = " << error / spec.length
            << ", strain energy / (mu V) = " << part->energies().strain / (mu * volume) << std::endl;
  EXPECT_LT(error, 1e-8 * spec.length);
  EXPECT_LT(part->energies().strain, 1e-12 * mu * volume);
}

TEST(FemPart, OutputSeriesHasThePhysicalTimes)
{
  PartSpec spec;
  const std::string dir = std::string(TUBERFLOW_COUPLING_FEM_WORK_DIR) + "/output_series";
  std::filesystem::remove_all(dir);
  const std::string file = write_part_file("output", part_text(spec), MPI_COMM_WORLD);
  FemPartOptions o = options(file, {1, 2});
  o.output_directory = dir;
  const auto part = create_fem_part(o, MPI_COMM_SELF);
  part->write_output();
  part->advance();
  part->advance();
  part->write_output();
  std::ifstream pvd(dir + "/fem.pvd");
  ASSERT_TRUE(pvd.good());
  const std::string text((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("timestep=\"0\""), std::string::npos) << text;
  EXPECT_NE(text.find("timestep=\"0.01\""), std::string::npos) << text;
  EXPECT_TRUE(std::filesystem::exists(dir + "/fem_0000.vtu"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/fem_0001.vtu"));
}

TEST(FemPart, BadInputNamesTheKey)
{
  const auto message = [](const FemPartOptions& o) {
    try
    {
      create_fem_part(o, MPI_COMM_SELF);
    }
    catch (const std::invalid_argument& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PartSpec spec;
  const std::string file = write_part_file("bad", part_text(spec), MPI_COMM_WORLD);
  EXPECT_NE(message(options("/nonexistent/part.prm", {1})).find("parameter file"), std::string::npos);
  EXPECT_NE(message(options(file, {7})).find("coupled boundary ids"), std::string::npos);
  EXPECT_NE(message(options(file, {0})).find("coupled boundary ids"), std::string::npos); // clamped
  EXPECT_NE(message(options(file, {})).find("coupled boundary ids"), std::string::npos);
  FemPartOptions negative = options(file, {1});
  negative.time_step = -1.0;
  EXPECT_NE(message(negative).find("time step"), std::string::npos);
  spec.solver = "modal";
  spec.model = "neo-Hookean";
  const std::string modal = write_part_file("bad_modal", part_text(spec), MPI_COMM_WORLD);
  EXPECT_NE(message(options(modal, {1})).find("Coupled part/Solver"), std::string::npos);

  const auto part = create_fem_part(options(file, {1}), MPI_COMM_SELF);
  EXPECT_THROW(part->set_surface_forces({1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(part->read_checkpoint(file), std::invalid_argument); // not a checkpoint
}
} // namespace tuberflow::coupling::testing
