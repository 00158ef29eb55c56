#pragma once
// Meshes of the deformable machine parts, generated from parameters or read from gmsh.
//
// Conventions (all parts): length unit m; material id 0 = rubber, 1 = steel (see "Material 0/1").
// Boundary ids:
//   cantilever : 0 root face x = 0 (clamp), 1 tip face x = L, 2 all other faces
//   blade      : 0 root face at the hub (clamped to the hub), 1 tip face, 2 front face z = +t/2
//                (DEM contact side), 3 all other faces
//   pintle belt: 0 support x = 0, 1 support x = span, 2 top face z = +t/2 (carries the tubers),
//                3 all other faces (including the faces left by the voids between the rods)
//   gmsh       : the physical tags of the boundary surfaces, material ids from the volume tags
#include <deal.II/base/parameter_handler.h>
#include <deal.II/distributed/tria.h>

#include <array>
#include <string>

namespace tuberflow::fem
{
enum class PartType
{
  cantilever,
  blade,
  pintle_belt,
  gmsh
};

/// Cantilever beam along x with a rectangular cross-section (verification case).
struct CantileverGeometry
{
  double length = 1.0;               ///< L [m]
  double width = 0.1;                ///< b, extent in y [m]
  double height = 0.1;               ///< h, extent in z [m]
  unsigned int cells_along = 10;     ///< cells along x [-]
  unsigned int cells_across = 1;     ///< cells along y and z [-]
};

/// Rubber blade: a plate radial to a hub that rotates about an axis through the origin.
/// The plate spans x in [r_hub, r_hub + L], y in [-W/2, W/2] (along the hub axis), z in [-t/2, t/2].
struct BladeGeometry
{
  double hub_radius = 0.05; ///< r_hub, radius where the blade root is clamped [m]
  double length = 0.15;     ///< L, free radial length [m]
  double width = 0.1;       ///< W, extent along the hub axis y [m]
  double thickness = 0.01;  ///< t [m]
  double element_size = 0.01; ///< target edge length of the cells [m]
};

/// Pintle-belt segment between two supports: two rubber straps (edges in y) carrying steel rods
/// (across y, pitch along x); the space between the rods and between the straps is void.
struct PintleBeltGeometry
{
  double span = 0.2;          ///< distance between the supports (x) [m]
  double width = 0.3;         ///< total belt width (y) [m]
  double thickness = 0.01;    ///< strap and rod thickness (z) [m]
  double strap_width = 0.05;  ///< width of each rubber strap (y) [m]
  double rod_pitch = 0.04;    ///< rod spacing along x [m]; span / pitch rods
  double rod_width = 0.01;    ///< rod extent along x [m]
  double element_size = 0.01; ///< target cell edge length [m]
};

struct GeometryParameters
{
  PartType part = PartType::cantilever;
  CantileverGeometry cantilever;
  BladeGeometry blade;
  PintleBeltGeometry belt;
  std::string mesh_file;               ///< gmsh .msh file (Part = gmsh)
  unsigned int global_refinements = 0; ///< uniform refinements of the generated mesh [-]
  /// Rotation of the part about an axis through the origin, applied before the offset: axis
  /// (unit after normalisation) and right-handed angle [deg]. Turns a generated part (a blade
  /// along +x) into the orientation a machine's frame needs.
  std::array<double, 3> rotation_axis{{0, 0, 1}};
  double rotation_angle_deg = 0;
  /// Translation of the part from where its generator (or mesh file) puts it [m], applied after
  /// the rotation: places a part in the machine's frame (several coupled parts side by side).
  std::array<double, 3> offset{};

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads subsection "Geometry"; throws InputError for inconsistent sizes or a missing mesh file.
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// Creates the coarse mesh with boundary and material ids, then refines it globally.
void create_part_mesh(const GeometryParameters& parameters,
                      dealii::Triangulation<3>& triangulation);
} // namespace tuberflow::fem
