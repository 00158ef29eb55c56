// Bad input -> std::invalid_argument (exit code 2 in the app) with a message naming key, value and
// allowed range; part meshes generated from parameters; the `tuberflow fem` subcommand.
#include "fem/boundary_conditions.h"
#include "fem/fem_case.h"
#include "fem/input_error.h"
#include "fem_test_utils.h"

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tuberflow::apps
{
int fem_command(const std::vector<std::string>& args, MPI_Comm comm);
}

namespace tuberflow::fem::testing
{
namespace
{
/// Runs `f`, expects std::invalid_argument whose message contains every string in `parts`.
template <typename F>
void expect_input_error(F&& f, const std::vector<std::string>& parts)
{
  try
  {
    f();
    ADD_FAILURE() << "no exception thrown";
  }
  catch (const std::invalid_argument& e)
  {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "message is not one line: " << msg;
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' missing in: " << msg;
  }
}

std::string with_material(const std::string& key, const std::string& value)
{
  return cantilever_prm(CantileverSpec{}) + "subsection Material 0\n  set " + key + " = " + value +
         "\nend\n";
}

double mesh_volume(const std::string& prm_text)
{
  const CaseParameters p = CaseParameters::parse(prm_text);
  dealii::parallel::distributed::Triangulation<3> tria(MPI_COMM_WORLD);
  create_part_mesh(p.geometry, tria);
  return dealii::GridTools::volume(tria);
}
} // namespace

TEST(InputErrors, InvalidMaterial)
{
  expect_input_error([] { CaseParameters::parse(with_material("Young's modulus", "-5")); },
                     {"Material 0/Young's modulus", "-5", "> 0 Pa"});
  expect_input_error([] { CaseParameters::parse(with_material("Poisson's ratio", "0.5")); },
                     {"Material 0/Poisson's ratio", "0.5", "(-1, 0.5)"});
  expect_input_error([] { CaseParameters::parse(with_material("Density", "0")); },
                     {"Material 0/Density", "0", "> 0 kg/m^3"});
}

TEST(InputErrors, MaterialsHaveNoDefaults)
{
  // A Material section with only some of its keys names the first missing one.
  const std::string partial =
    "subsection Geometry\n set Part = cantilever\n subsection Cantilever\n  set Length = 1\n"
    "  set Width = 0.1\n  set Height = 0.1\n end\nend\n"
    "subsection Material 0\n set Young's modulus = 1e7\n set Poisson's ratio = 0.3\nend\n";
  expect_input_error([&] { CaseParameters::parse(partial); },
                     {"Material 0/Density", "is not set; it is required"});
  // A mesh with rod cells (material id 1) but no Material 1: an error before any output, not
  // the steel the part once fell back to.
  const std::string belt_without_rods =
    "subsection Geometry\n set Part = pintle belt\n subsection Pintle belt\n"
    "  set Span = 0.2\n  set Width = 0.3\n  set Thickness = 0.01\n  set Strap width = 0.05\n"
    "  set Rod pitch = 0.04\n  set Rod width = 0.01\n  set Element size = 0.02\n end\nend\n"
    "subsection Material 0\n set Young's modulus = 2e7\n set Poisson's ratio = 0.47\n"
    " set Density = 1100\nend\n"
    "subsection Boundary conditions\n set Clamped boundary ids = 0, 1\nend\n";
  expect_input_error(
    [&] { run_case(CaseParameters::parse(belt_without_rods), MPI_COMM_WORLD, ""); },
    {"Material 1/Young's modulus is not set; it is required", "material id 1"});
}

TEST(InputErrors, PartDimensionsHaveNoDefaults)
{
  expect_input_error([] { CaseParameters::parse("subsection Material 0\nend\n"); },
                     {"Geometry/Part is not set; it is required", "pintle belt"});
  expect_input_error(
    [] {
      CaseParameters::parse("subsection Geometry\n set Part = cantilever\n subsection Cantilever\n"
                            "  set Length = 1\n  set Height = 0.1\n end\nend\n");
    },
    {"Geometry/Cantilever/Width is not set; it is required", "> 0 m"});
  // Only the chosen part's dimensions are read: a cantilever needs no blade keys.
  EXPECT_NO_THROW(CaseParameters::parse(cantilever_prm(CantileverSpec{})));
}

// Time/Time step and Time/End time have no defaults: `tuberflow fem` requires them where the
// scheme uses them (the checks come before any mesh or output), a static solve of constant loads
// needs neither, and a value that is not a number is named.
TEST(InputErrors, TimeKeysRequiredWhereUsed)
{
  const std::string base = cantilever_prm(CantileverSpec{});
  const auto run = [&](const std::string& extra)
  { return run_case(CaseParameters::parse(base + extra), MPI_COMM_WORLD, ""); };
  expect_input_error([&] { run("subsection Time\n set Scheme = newmark\n set End time = 1\nend\n"); },
                     {"Time/Time step is not set; it is required", "Time/Scheme = newmark", "> 0 s"});
  expect_input_error([&] { run("subsection Time\n set Scheme = newmark\n set Time step = 1e-3\nend\n"); },
                     {"Time/End time is not set; it is required", "Time/Scheme = newmark"});
  expect_input_error(
    [&] { run("subsection Boundary conditions\n set Ramp time = 0.1\nend\n"); },
    {"Time/End time is not set; it is required", "time-dependent boundary conditions"});
  expect_input_error([&] { CaseParameters::parse(base + "subsection Time\n set Time step = 1 ms\nend\n"); },
                     {"Time/Time step = 1 ms is invalid: allowed a number"});
  expect_input_error([&] { CaseParameters::parse(base + "subsection Time\n set End time = -1\nend\n"); },
                     {"Time/End time = -1 is invalid", ">= 0 s"});
  const CaseParameters p = CaseParameters::parse(base);
  EXPECT_TRUE(std::isnan(p.time.time_step) && std::isnan(p.time.end_time));
  EXPECT_NO_THROW(p.time.require_for_case(p.boundary.time_dependent()));
}

TEST(InputErrors, InvalidMaterialModelAndNewtonParameters)
{
  const std::string base = cantilever_prm(CantileverSpec{});
  const auto with = [&](const std::string& section, const std::string& key_value) {
    return base + "subsection " + section + "\n  set " + key_value + "\nend\n";
  };
  // Selection pattern: the message names the key with its subsection, the value and the choices.
  expect_input_error([&] { CaseParameters::parse(with("Material model", "Model = neo-hooke")); },
                     {"Material model/Model", "neo-hooke", "linear|neo-Hookean"});
  expect_input_error(
    [&] { CaseParameters::parse(with("Nonlinear solver", "Max iterations = 0")); },
    {"Nonlinear solver/Max iterations", "0"});
  expect_input_error([&] { CaseParameters::parse(with("Nonlinear solver", "Load steps = 0")); },
                     {"Nonlinear solver/Load steps", "0"});
  expect_input_error(
    [&] { CaseParameters::parse(with("Nonlinear solver", "Residual tolerance = 0")); },
    {"Nonlinear solver/Residual tolerance", "0"});
  // lambda < 0 (nu < 0) is allowed for the linear model only.
  const std::string auxetic = with("Material 0", "Poisson's ratio = -0.2");
  EXPECT_NO_THROW(CaseParameters::parse(auxetic));
  expect_input_error(
    [&] {
      CaseParameters::parse(auxetic +
                            "subsection Material model\n  set Model = neo-Hookean\nend\n");
    },
    {"Material 0/Poisson's ratio", "-0.2", "[0, 0.5)", "neo-Hookean"});
  EXPECT_EQ(CaseParameters::parse(with("Material model", "Model = neo-Hookean")).materials.model,
            MaterialModel::neo_hookean);
  EXPECT_EQ(CaseParameters::parse(base).materials.model, MaterialModel::linear);
}

TEST(InputErrors, MissingMeshFile)
{
  expect_input_error(
    [] {
      CaseParameters::parse("subsection Geometry\n set Part = gmsh\n set Mesh file = /no/such.msh\n"
                            "end\n");
    },
    {"Geometry/Mesh file", "/no/such.msh", "existing"});
}

TEST(InputErrors, UnknownBoundaryId)
{
  const CaseParameters p = CaseParameters::parse(
    cantilever_prm(CantileverSpec{}) +
    "subsection Boundary conditions\n set Clamped boundary ids = 7\nend\n");
  dealii::parallel::distributed::Triangulation<3> tria(MPI_COMM_WORLD);
  create_part_mesh(p.geometry, tria);
  expect_input_error([&] { p.boundary.validate(tria); },
                     {"Boundary conditions/Clamped boundary ids", "7", "{0, 1, 2}"});
}

TEST(InputErrors, UnknownKeyAndOutOfRangeValue)
{
  expect_input_error([] { CaseParameters::parse("subsection Time\n set Tme step = 1\nend\n"); },
                     {"Tme step"});
  expect_input_error(
    [] { CaseParameters::parse("subsection Discretisation\n set Polynomial degree = 9\nend\n"); },
    {"Polynomial degree", "9"});
  expect_input_error([] { CaseParameters::read("/no/such/case.prm"); },
                     {"parameter file", "/no/such/case.prm"});
}

TEST(InputErrors, SubcommandArguments)
{
  expect_input_error([] { apps::fem_command({}, MPI_COMM_WORLD); }, {"usage"});
  expect_input_error([] { apps::fem_command({"a.prm", "--bogus"}, MPI_COMM_WORLD); },
                     {"--bogus"});
  expect_input_error([] { apps::fem_command({"/no/such/case.prm"}, MPI_COMM_WORLD); },
                     {"/no/such/case.prm"});
  // A bad Material model/Model is reported before anything is written (the driver maps this
  // to exit code 2: ctest fem.bad_material_model_exits_2).
  const std::string dir =
    (std::filesystem::temp_directory_path() / "tuberflow_fem_bad_model").string();
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::filesystem::remove_all(dir);
  MPI_Barrier(MPI_COMM_WORLD);
  expect_input_error(
    [&] {
      apps::fem_command({TUBERFLOW_FEM_TEST_DATA "/bad_material_model.prm", "--output", dir},
                        MPI_COMM_WORLD);
    },
    {"Material model/Model", "neo-hooke", "linear|neo-Hookean"});
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(PartGeometry, PintleBeltHasStrapsRodsAndVoids)
{
  // Span 0.2 m, pitch 0.04 m -> 5 rods of 0.01 m across the full 0.3 m width, straps 2 x 0.05 m.
  const double t = 0.01;
  const double rods = 5 * 0.01 * 0.3 * t;
  const double straps = 2 * 0.05 * (0.2 - 5 * 0.01) * t;
  EXPECT_NEAR(mesh_volume("subsection Geometry\n set Part = pintle belt\n subsection Pintle belt\n"
                          "  set Span = 0.2\n  set Width = 0.3\n  set Thickness = 0.01\n"
                          "  set Strap width = 0.05\n  set Rod pitch = 0.04\n  set Rod width = 0.01\n"
                          " end\nend\n"), rods + straps,
              1.0e-12);
}

TEST(PartGeometry, BladeIsARadialPlate)
{
  EXPECT_NEAR(mesh_volume("subsection Geometry\n set Part = blade\n subsection Blade\n" "  set Hub radius = 0.05\n  set Length = 0.15\n  set Width = 0.1\n  set Thickness = 0.01\n"
                          " end\nend\n"), 0.15 * 0.1 * 0.01,
              1.0e-12);
}

TEST(PartGeometry, GmshBarUnderUniaxialTension)
{
  // 2 x 1 x 1 m bar of two hexahedra (tests/fem/data/bar.msh): physical surface 1 (x = 0) is
  // clamped, 2 (x = 2) carries sigma = 1 kPa, volume tag 1 -> Material 1. With nu = 0 the clamp
  // does not restrain any contraction: u_x(L) = sigma L / E exactly.
  const double sigma = 1000.0, E = 1.0e6, L = 2.0;
  const std::string prm =
    "subsection Geometry\n set Part = gmsh\n set Mesh file = " TUBERFLOW_FEM_TEST_DATA
    "/bar.msh\nend\n"
    "subsection Material 1\n set Young's modulus = 1e6\n set Poisson's ratio = 0\n"
    " set Density = 7850\nend\n"
    "subsection Boundary conditions\n set Clamped boundary ids = 1\n"
    " set Traction boundary ids = 2\n set Traction = 1000, 0, 0\nend\n"
    "subsection Linear solver\n set Relative tolerance = 1e-12\nend\n"
    "subsection Output\n set Monitor point = 2, 0.5, 0.5\nend\n";
  const CaseSummary s = run_case(CaseParameters::parse(prm), MPI_COMM_WORLD, "");
  EXPECT_NEAR(s.monitor_displacement[0], sigma * L / E, 1.0e-8 * sigma * L / E);
  EXPECT_NEAR(s.monitor_displacement[1], 0.0, 1.0e-12);
  EXPECT_EQ(s.n_cells, 2u);
}

TEST(BoundaryConditions, HubRotationIsRigid)
{
  // Quarter turn about y through the origin after t = T_ramp/2 + (pi/2)/omega.
  const double omega = 2.0, ramp = 0.5;
  HubRotation hub(dealii::Point<3>(), dealii::Tensor<1, 3>({0.0, 2.0, 0.0}), omega, ramp);
  hub.set_time(ramp / 2.0 + M_PI / 2.0 / omega);
  EXPECT_NEAR(hub.angle(hub.get_time()), M_PI / 2.0, 1.0e-12);
  const dealii::Point<3> X(1.0, 0.3, 0.0);
  dealii::Vector<double> u(3);
  hub.vector_value(X, u);
  // R_y(pi/2) (1, 0.3, 0) = (0, 0.3, -1)
  EXPECT_NEAR(X[0] + u[0], 0.0, 1.0e-12);
  EXPECT_NEAR(X[1] + u[1], 0.3, 1.0e-12);
  EXPECT_NEAR(X[2] + u[2], -1.0, 1.0e-12);
  EXPECT_NEAR(ramp_factor(0.25, ramp), 0.5, 1.0e-15);
}

TEST(BoundaryConditions, StaticBladeFollowsSmallHubRotation)
{
  // Hub angle theta = omega (t - T_ramp / 2) = 0.01 rad at t = End time, no loads: the blade
  // turns rigidly, tip displacement = (R - I) X_tip up to the O(theta^2) linearisation error.
  const double omega = 0.1, ramp = 0.2, theta = 0.01;
  const double t_end = theta / omega + ramp / 2.0;
  std::ostringstream prm;
  prm << "subsection Geometry\n set Part = blade\n subsection Blade\n  set Element size = 0.02\n"
      << "  set Hub radius = 0.05\n  set Length = 0.15\n  set Width = 0.1\n  set Thickness = 0.01\n"
      << " end\nend\n" << "subsection Material 0\n set Young's modulus = 5e6\n set Poisson's ratio = 0.47\n set Density = 1100\nend\n"
      << "subsection Boundary conditions\n set Clamped boundary ids =\n"
      << " set Hub boundary ids = 0\n set Hub angular velocity = " << omega
      << "\n set Ramp time = " << ramp << "\nend\nsubsection Time\n set End time = " << t_end
      << "\nend\nsubsection Linear solver\n set Relative tolerance = 1e-12\nend\n"
      << "subsection Output\n set Monitor point = 0.2, 0, 0\nend\n";
  const CaseSummary s = run_case(CaseParameters::parse(prm.str()), MPI_COMM_WORLD, "");
  HubRotation hub(dealii::Point<3>(), dealii::Tensor<1, 3>({0.0, 1.0, 0.0}), omega, ramp);
  hub.set_time(t_end);
  dealii::Vector<double> rigid(3);
  hub.vector_value(dealii::Point<3>(0.2, 0.0, 0.0), rigid);
  const double tolerance = theta; // relative, O(theta)
  for (unsigned int d = 0; d < 3; ++d)
    EXPECT_NEAR(s.monitor_displacement[d], rigid[d], tolerance * rigid.l2_norm()) << d;
}

TEST(Subcommand, CantileverCaseWritesSummary)
{
  const std::string dir = (std::filesystem::temp_directory_path() / "tuberflow_fem_cmd").string();
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::filesystem::remove_all(dir);
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_EQ(apps::fem_command({TUBERFLOW_FEM_INPUTS "/cantilever.prm", "--output", dir},
                              MPI_COMM_WORLD),
            0);
  MPI_Barrier(MPI_COMM_WORLD);
  std::ifstream in(dir + "/summary.json");
  ASSERT_TRUE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("\"first_frequency_hz\""), std::string::npos);
  EXPECT_NE(text.str().find("\"monitor_displacement_m\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json.tmp"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/solution.pvd"));
}
} // namespace tuberflow::fem::testing
