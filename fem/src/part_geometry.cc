#include "fem/part_geometry.h"

#include "fem/input_error.h"

#include <deal.II/base/table.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace tuberflow::fem
{
namespace
{
using dealii::Point;
using dealii::types::boundary_id;
using dealii::types::material_id;

constexpr material_id rubber_id = 0;
constexpr material_id steel_id = 1;

/// Relative tolerance for "face lies on the plane x = c".
constexpr double plane_tolerance = 1.0e-8;

bool on_plane(const double x, const double c, const double size)
{
  return std::abs(x - c) <= plane_tolerance * size;
}

/// Number of cells needed to resolve `length` with cells of at most `h`.
unsigned int n_cells(const double length, const double h)
{
  return std::max(1u, static_cast<unsigned int>(std::ceil(length / h - plane_tolerance)));
}

/// Sets boundary ids by face position: x = x_root -> 0, x = x_tip -> 1, z = z_top -> `top_id`
/// (if top_id != other_id), else `other_id`.
void colour_faces(dealii::Triangulation<3>& tria, const double x_root, const double x_tip,
                  const double z_top, const boundary_id top_id, const boundary_id other_id,
                  const double size)
{
  for (const auto& cell : tria.active_cell_iterators())
    for (const auto& face : cell->face_iterators())
      if (face->at_boundary())
      {
        const Point<3> c = face->center();
        if (on_plane(c[0], x_root, size))
          face->set_boundary_id(0);
        else if (on_plane(c[0], x_tip, size))
          face->set_boundary_id(1);
        else if (top_id != other_id && on_plane(c[2], z_top, size))
          face->set_boundary_id(top_id);
        else
          face->set_boundary_id(other_id);
      }
}

void make_cantilever(const CantileverGeometry& g, dealii::Triangulation<3>& tria)
{
  const std::vector<unsigned int> reps = {g.cells_along, g.cells_across, g.cells_across};
  dealii::GridGenerator::subdivided_hyper_rectangle(
    tria, reps, Point<3>(0.0, -g.width / 2, -g.height / 2),
    Point<3>(g.length, g.width / 2, g.height / 2));
  colour_faces(tria, 0.0, g.length, g.height / 2, 2, 2, g.length);
  for (const auto& cell : tria.active_cell_iterators())
    cell->set_material_id(rubber_id);
}

void make_blade(const BladeGeometry& g, dealii::Triangulation<3>& tria)
{
  const std::vector<unsigned int> reps = {n_cells(g.length, g.element_size),
                                          n_cells(g.width, g.element_size),
                                          n_cells(g.thickness, g.element_size)};
  dealii::GridGenerator::subdivided_hyper_rectangle(
    tria, reps, Point<3>(g.hub_radius, -g.width / 2, -g.thickness / 2),
    Point<3>(g.hub_radius + g.length, g.width / 2, g.thickness / 2));
  colour_faces(tria, g.hub_radius, g.hub_radius + g.length, g.thickness / 2, 2, 3,
               g.hub_radius + g.length);
  for (const auto& cell : tria.active_cell_iterators())
    cell->set_material_id(rubber_id);
}

/// Splits `segments` (lengths, with a flag each) into cells of at most h; returns step sizes and,
/// per step, the flag of its segment.
void subdivide(const std::vector<std::pair<double, bool>>& segments, const double h,
               std::vector<double>& steps, std::vector<bool>& flags)
{
  for (const auto& [length, flag] : segments)
  {
    const unsigned int n = n_cells(length, h);
    for (unsigned int i = 0; i < n; ++i)
    {
      steps.push_back(length / n);
      flags.push_back(flag);
    }
  }
}

void make_pintle_belt(const PintleBeltGeometry& g, dealii::Triangulation<3>& tria)
{
  const unsigned int n_rods =
    std::max(1u, static_cast<unsigned int>(std::lround(g.span / g.rod_pitch)));
  const double pitch = g.span / n_rods;
  const double half_gap = (pitch - g.rod_width) / 2;

  // x: per pitch [half gap | rod | half gap]; flag = "is rod"
  std::vector<std::pair<double, bool>> x_segments;
  for (unsigned int r = 0; r < n_rods; ++r)
  {
    x_segments.push_back({half_gap, false});
    x_segments.push_back({g.rod_width, true});
    x_segments.push_back({half_gap, false});
  }
  // y: [strap | void between straps | strap]; flag = "is strap"
  const std::vector<std::pair<double, bool>> y_segments = {
    {g.strap_width, true}, {g.width - 2 * g.strap_width, false}, {g.strap_width, true}};

  std::vector<std::vector<double>> steps(3);
  std::vector<bool> is_rod, is_strap, unused;
  subdivide(x_segments, g.element_size, steps[0], is_rod);
  subdivide(y_segments, g.element_size, steps[1], is_strap);
  subdivide({{g.thickness, true}}, g.element_size, steps[2], unused);

  dealii::Table<3, material_id> ids(steps[0].size(), steps[1].size(), steps[2].size());
  for (unsigned int i = 0; i < steps[0].size(); ++i)
    for (unsigned int j = 0; j < steps[1].size(); ++j)
      for (unsigned int k = 0; k < steps[2].size(); ++k)
        ids[i][j][k] = is_rod[i] ? steel_id
                                 : (is_strap[j] ? rubber_id : dealii::numbers::invalid_material_id);

  dealii::GridGenerator::subdivided_hyper_rectangle(
    tria, steps, Point<3>(0.0, -g.width / 2, -g.thickness / 2), ids);
  colour_faces(tria, 0.0, g.span, g.thickness / 2, 2, 3, g.span);
}

void read_gmsh(const std::string& file, dealii::Triangulation<3>& tria)
{
  dealii::GridIn<3> grid_in(tria);
  std::ifstream in(file);
  try
  {
    grid_in.read_msh(in);
  }
  catch (const dealii::ExceptionBase& e)
  {
    std::ostringstream info;
    e.print_info(info);
    std::string one_line;
    for (const char c : info.str())
      one_line += (c == '\n') ? ' ' : c;
    throw InputError("Geometry/Mesh file = '" + file + "' is invalid: allowed a gmsh .msh file "
                     "(format 2 or 4) with hexahedra; " + one_line);
  }
}
} // namespace

void GeometryParameters::declare_parameters(dealii::ParameterHandler& prm)
{
  using namespace dealii::Patterns;
  prm.enter_subsection("Geometry");
  prm.declare_entry("Part", "", Anything(),
                    "Which part to mesh: cantilever | blade | pintle belt | gmsh (required); "
                    "boundary/material id conventions in fem/part_geometry.h");
  prm.declare_entry("Global refinements", "0", Integer(0, 6),
                    "Uniform refinements of the generated or imported mesh [-]");
  prm.declare_entry("Mesh file", "", Anything(), "gmsh .msh file, used when Part = gmsh");
  prm.declare_entry("Rotation axis", "0, 0, 1", List(Double(), 3, 3),
                    "Axis through the origin about which the part is turned by Rotation angle, "
                    "before the Offset (x, y, z) [-], any non-zero length");
  prm.declare_entry("Rotation angle", "0", Double(-360, 360),
                    "Right-handed angle of that rotation [deg], in [-360, 360]; a hub's "
                    "Boundary conditions/Hub axis point and direction are not turned with it");
  prm.declare_entry("Offset", "0, 0, 0", List(Double(), 3, 3),
                    "Translation of the part from where its generator or mesh file puts it, "
                    "after the rotation (x, y, z) [m], e.g. a second coupled part beside the "
                    "first; a hub's Boundary conditions/Hub axis point is not moved with it");

  prm.enter_subsection("Cantilever");
  prm.declare_entry("Length", "", Anything(), "Beam length L along x [m] (required)");
  prm.declare_entry("Width", "", Anything(), "Cross-section width b along y [m] (required)");
  prm.declare_entry("Height", "", Anything(), "Cross-section height h along z [m] (required)");
  prm.declare_entry("Cells along length", "10", Integer(1, 1000), "Cells along x [-]");
  prm.declare_entry("Cells across", "1", Integer(1, 100), "Cells along y and along z [-]");
  prm.leave_subsection();

  prm.enter_subsection("Blade");
  prm.declare_entry("Hub radius", "", Anything(), "Radius of the blade root on the hub [m] (required)");
  prm.declare_entry("Length", "", Anything(), "Free radial length of the blade [m] (required)");
  prm.declare_entry("Width", "", Anything(), "Blade extent along the hub axis (y) [m] (required)");
  prm.declare_entry("Thickness", "", Anything(), "Blade thickness (z) [m] (required)");
  prm.declare_entry("Element size", "0.01", Double(0.0), "Target cell edge length [m]");
  prm.leave_subsection();

  prm.enter_subsection("Pintle belt");
  prm.declare_entry("Span", "", Anything(), "Distance between the two supports (x) [m] (required)");
  prm.declare_entry("Width", "", Anything(), "Total belt width (y) [m] (required)");
  prm.declare_entry("Thickness", "", Anything(), "Strap and rod thickness (z) [m] (required)");
  prm.declare_entry("Strap width", "", Anything(), "Width of each of the two straps [m] (required)");
  prm.declare_entry("Rod pitch", "", Anything(), "Rod spacing along x [m] (required)");
  prm.declare_entry("Rod width", "", Anything(), "Rod extent along x [m], < pitch (required)");
  prm.declare_entry("Element size", "0.01", Double(0.0), "Target cell edge length [m]");
  prm.leave_subsection();
  prm.leave_subsection();
}

namespace
{
/// A dimension of subsection Geometry/<where> (entered): no default, > 0 m (>= 0 m with
/// `may_be_zero`); InputError naming the key when it is not set, not a number or out of range.
double dimension(dealii::ParameterHandler& prm, const std::string& where, const char* key,
                 const bool may_be_zero = false)
{
  const std::string path = "Geometry/" + where + "/" + key;
  const char* allowed = may_be_zero ? ">= 0 m" : "> 0 m";
  const double v = required_number(prm.get(key), path, allowed);
  require(may_be_zero ? v >= 0.0 : v > 0.0, path, v, allowed);
  return v;
}

/// A key with a default that must be positive (the patterns only guarantee >= 0) [m].
double positive_size(dealii::ParameterHandler& prm, const std::string& where, const char* key)
{
  const double v = prm.get_double(key);
  require(v > 0.0, "Geometry/" + where + "/" + key, v, "> 0 m");
  return v;
}

PartType part_type(const std::string& p)
{
  if (p.find_first_not_of(" \t") == std::string::npos)
    throw InputError("Geometry/Part is not set; it is required, one of cantilever, blade, "
                     "pintle belt, gmsh");
  require(p == "cantilever" || p == "blade" || p == "gmsh" || p == "pintle belt", "Geometry/Part",
          p, "cantilever, blade, pintle belt or gmsh");
  return p == "cantilever" ? PartType::cantilever
         : p == "blade"    ? PartType::blade
         : p == "gmsh"     ? PartType::gmsh
                           : PartType::pintle_belt;
}

void parse_cantilever(dealii::ParameterHandler& prm, CantileverGeometry& c)
{
  const std::string where = "Cantilever";
  prm.enter_subsection(where);
  c.length = dimension(prm, where, "Length");
  c.width = dimension(prm, where, "Width");
  c.height = dimension(prm, where, "Height");
  c.cells_along = prm.get_integer("Cells along length");
  c.cells_across = prm.get_integer("Cells across");
  prm.leave_subsection();
}

void parse_blade(dealii::ParameterHandler& prm, BladeGeometry& b)
{
  const std::string where = "Blade";
  prm.enter_subsection(where);
  b.hub_radius = dimension(prm, where, "Hub radius", true);
  b.length = dimension(prm, where, "Length");
  b.width = dimension(prm, where, "Width");
  b.thickness = dimension(prm, where, "Thickness");
  b.element_size = positive_size(prm, where, "Element size");
  prm.leave_subsection();
}

void parse_pintle_belt(dealii::ParameterHandler& prm, PintleBeltGeometry& b)
{
  const std::string where = "Pintle belt";
  prm.enter_subsection(where);
  b.span = dimension(prm, where, "Span");
  b.width = dimension(prm, where, "Width");
  b.thickness = dimension(prm, where, "Thickness");
  b.strap_width = dimension(prm, where, "Strap width");
  b.rod_pitch = dimension(prm, where, "Rod pitch");
  b.rod_width = dimension(prm, where, "Rod width");
  b.element_size = positive_size(prm, where, "Element size");
  prm.leave_subsection();
  require(b.rod_width < b.rod_pitch, "Geometry/Pintle belt/Rod width", b.rod_width,
          "< Rod pitch = " + std::to_string(b.rod_pitch) + " m");
  require(b.width > 2 * b.strap_width, "Geometry/Pintle belt/Width", b.width,
          "> 2 * Strap width = " + std::to_string(2 * b.strap_width) + " m");
}
} // namespace

void GeometryParameters::parse_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Geometry");
  part = part_type(prm.get("Part"));
  global_refinements = prm.get_integer("Global refinements");
  mesh_file = prm.get("Mesh file");
  const auto o = dealii::Utilities::string_to_double(
      dealii::Utilities::split_string_list(prm.get("Offset")));
  for (unsigned int d = 0; d < 3; ++d)
    offset[d] = o[d];
  const auto a = dealii::Utilities::string_to_double(
      dealii::Utilities::split_string_list(prm.get("Rotation axis")));
  for (unsigned int d = 0; d < 3; ++d)
    rotation_axis[d] = a[d];
  rotation_angle_deg = prm.get_double("Rotation angle");
  require(rotation_angle_deg == 0 || a[0] * a[0] + a[1] * a[1] + a[2] * a[2] > 0,
          "Geometry/Rotation axis", prm.get("Rotation axis"),
          "a non-zero vector when Geometry/Rotation angle is not 0");
  // Only the chosen part's dimensions are read; they have no defaults.
  if (part == PartType::cantilever)
    parse_cantilever(prm, cantilever);
  if (part == PartType::blade)
    parse_blade(prm, blade);
  if (part == PartType::pintle_belt)
    parse_pintle_belt(prm, belt);
  prm.leave_subsection();
  if (part == PartType::gmsh)
  {
    std::ifstream probe(mesh_file);
    require(!mesh_file.empty() && probe.good(), "Geometry/Mesh file", "'" + mesh_file + "'",
            "an existing, readable gmsh .msh file");
  }
}

void create_part_mesh(const GeometryParameters& parameters,
                      dealii::Triangulation<3>& triangulation)
{
  switch (parameters.part)
  {
  case PartType::cantilever:
    make_cantilever(parameters.cantilever, triangulation);
    break;
  case PartType::blade:
    make_blade(parameters.blade, triangulation);
    break;
  case PartType::pintle_belt:
    make_pintle_belt(parameters.belt, triangulation);
    break;
  case PartType::gmsh:
    read_gmsh(parameters.mesh_file, triangulation);
    break;
  }
  if (parameters.rotation_angle_deg != 0)
  {
    dealii::Tensor<1, 3> axis({parameters.rotation_axis[0], parameters.rotation_axis[1],
                               parameters.rotation_axis[2]});
    axis /= axis.norm();
    constexpr double radians_per_degree = M_PI / 180.0;
    dealii::GridTools::rotate(axis, parameters.rotation_angle_deg * radians_per_degree,
                              triangulation);
  }
  const dealii::Tensor<1, 3> shift({parameters.offset[0], parameters.offset[1], parameters.offset[2]});
  if (shift.norm() > 0) // the parts have no curved manifolds: moving the vertices moves the part
    dealii::GridTools::shift(shift, triangulation);
  triangulation.refine_global(parameters.global_refinements);
}
} // namespace tuberflow::fem
