#include "machines/paper1_rig/rig_spec.h"
#include "util/angles.h"

#include <cmath>

namespace tuberflow::apps
{
using prm::ParameterHandler;
namespace Patterns = prm::Patterns;
namespace
{
using util::rad;
/// The rig's geometry that the paper leaves open (assumptions, inputs/paper1/rig.prm).
void declare_geometry(ParameterHandler& prm)
{
  prm.declare_entry("rod diameter", "", Required(Patterns::Double(0.001, 0.1)),
                    "Steel rod diameter [m].");
  prm.declare_entry("rod pitch", "", Required(Patterns::Double(0.005, 0.2)),
                    "Rod spacing [m] (paper: 27.85 mm); rounded so that the chain closes.");
  prm.declare_entry("belt width", "", Required(Patterns::Double(0.1, 3)),
                    "Rod length = clear belt width [m].");
  prm.declare_entry("belt length", "", Required(Patterns::Double(0.3, 10)),
                    "Distance of the tail and discharge sprocket axes along the incline [m].");
  prm.declare_entry("sprocket radius", "", Required(Patterns::Double(0.01, 0.5)),
                    "Pitch radius of both sprockets [m].");
  prm.declare_entry("side wall height", "", Required(Patterns::Double(0.01, 2)),
                    "Height of the belt's side walls above the rods [m].");
  prm.declare_entry("start delay", "", Required(Patterns::Double(0, 10)),
                    "The belt starts after this time, when the placed tubers have settled [s].");
  prm.declare_entry("fill start", "", Required(Patterns::Double(0, 10)),
                    "Tubers are placed from this distance past the tail sprocket axis [m].");
  prm.declare_entry("fill length", "", Required(Patterns::Double(0.05, 10)),
                    "... over this length of belt, in as many layers as needed [m].");
  prm.declare_entry("placement gap", "", Required(Patterns::Double(0, 0.1)),
                    "Clearance between placed tubers [m].");
  prm.declare_entry("plate angle", "", Required(Patterns::Double(5, 85)),
                    "Impact plate inclination [deg] (paper: 45).");
  prm.declare_entry("plate length", "", Required(Patterns::Double(0.05, 5)),
                    "Impact plate length along its slope [m].");
  prm.declare_entry("plate width", "", Required(Patterns::Double(0.05, 5)), "Impact plate width (y) [m].");
  prm.declare_entry("plate top height", "", Required(Patterns::Double(0.05, 3)),
                    "Height of the plate's upper edge above the floor [m].");
  prm.declare_entry("plate top offset", "", Required(Patterns::Double(-2, 2)),
                    "x of the plate's upper edge; the discharge sprocket axis is at x = 0 [m].");
  prm.declare_entry("box length", "", Required(Patterns::Double(0.05, 5)),
                    "Retention box inside length (x) [m].");
  prm.declare_entry("box width", "", Required(Patterns::Double(0.05, 5)),
                    "Retention box inside width (y) [m].");
  prm.declare_entry("box height", "", Required(Patterns::Double(0.02, 3)),
                    "Retention box wall height [m].");
  prm.declare_entry("box floor height", "", Required(Patterns::Double(0.001, 2)),
      "Box floor above the floor z = 0 (the domain's bottom, where fallen tubers leave) [m].");
  prm.declare_entry("box overhang", "", Required(Patterns::Double(0, 5)),
                    "The box starts this far (x) before the plate's lower edge [m].");
  prm.declare_entry("check interval", "0.05", Patterns::Double(1e-4, 10),
                    "Time between checks whether every tuber is retained or gone [s].");
}

/// The compliant belt (issue 13; inputs/paper1/compliant_belt.prm): declared and read together.
void declare_compliant_belt(ParameterHandler& prm)
{
  prm.declare_entry(
      "compliant belt", "false", Patterns::Bool(),
      "false: rigid rod chain. true: the rods of the upper strand ride on a rubber strap, a "
      "coupled FEM part (a `Coupling` section naming mesh wall belt_strap; include "
      "inputs/paper1/compliant_belt.prm): each rod is displaced with the strap under it and "
      "hands its contact forces to it; elsewhere the chain is rigid as before.");
  prm.declare_entry("strap surface file", "", Patterns::Anything(),
                    "compliant belt: STL of the strap's FEM surface in its body frame (x along "
                    "the upper strand from the tail sprocket's tangent point, y across, the top "
                    "face at z = 0, under the rods), relative to the case file; "
                    "`tuberflow fem-surface` writes it from the part file.");
  prm.declare_entry("strap offset bound", "0.1", Patterns::Double(1e-4, 1),
                    "compliant belt: largest displacement of a rod by the strap [m]; a larger "
                    "one stops the run with an error (it bounds the rod search, never silently).");
}

void parse_compliant_belt(Section& s, Paper1RigSpec& r)
{
  r.compliant_belt = s.boolean("compliant belt");
  r.strap_surface_file = s.text("strap surface file");
  r.strap_offset_bound = s.real("strap offset bound");
  if (r.compliant_belt && r.strap_surface_file.empty())
    throw InputError(s.path("strap surface file") + " is empty: " + s.path("compliant belt") +
                     " = true needs the strap's surface (inputs/paper1/strap_surface.stl)");
}
} // namespace

void Paper1RigSpec::declare_parameters(ParameterHandler& prm)
{
  prm.enter_subsection("Paper1 rig");
  prm.declare_entry("enable", "false", Patterns::Bool(),
                    "Generate the Paper 1 validation rig (belt, plate, box, tubers, sensors). The "
                    "rig sets the domain itself and needs no Walls or Insertion entries.");
  prm.declare_entry("belt speed", "", Required(Patterns::Double(0.01, 5)),
                    "v_B: belt speed [m/s] (Table 2: 20 and 60 m/min = 0.333 and 1 m/s).");
  prm.declare_entry("belt slip", "0", Patterns::Double(0, 0.9),
                    "s: slip of the belt on its drive [-]: the rods run at (1 - s) v_B, slower "
                    "than the nominal belt speed (a worn drive, a wet belt; not in Paper 1, "
                    "which gives the nominal speed only). 0: no slip.");
  prm.declare_entry("head angle", "", Required(Patterns::Double(0, 45)),
                    "alpha_B: inclination of the conveyor head [deg] (Table 2: 20 to 27.5 deg).");
  prm.declare_entry("base height", "", Required(Patterns::Double(0.3, 3)),
                    "H_B: height of the discharge sprocket axis above the floor [m] (Table 2: "
                    "L = 1.05 m, H = 1.17 m).");
  prm.declare_entry("potato set", "", Required(Patterns::Anything()),
                    "Label of the potato set (tables, plots).");
  prm.declare_entry("tuber count", "", Required(Patterns::Integer(1, 5000)),
                    "Tubers in the set (Table 2).");
  prm.declare_entry("tuber mean mass", "", Required(Patterns::Double(0.01, 2)),
                    "Average tuber mass of the set [kg] (Table 2; Table 1: 0.1199 kg).");
  prm.declare_entry("tuber mass std", "", Required(Patterns::Double(0, 1)),
                    "sigma_m: standard deviation of the tuber mass [kg] (Table 1: 0.030 kg).");
  prm.declare_entry("tuber length", "", Required(Patterns::Double(0.01, 0.5)),
                    "Tuber length at the reference mass [m] (Table 1: 74.8 mm).");
  prm.declare_entry("tuber tip radius", "", Required(Patterns::Double(0.005, 0.2)),
                    "Tip radius at the reference mass [m] (Table 1: 21.4 mm).");
  prm.declare_entry("tuber reference mass", "", Required(Patterns::Double(0.01, 2)),
                    "Mass of the tuber with that length and tip radius [kg] (Table 1: 119.9 g); "
                    "every tuber is this shape scaled to its own mass (Eq. 1).");
  prm.declare_entry("tuber shape", "clump", Patterns::Selection("clump|sphere"),
                    "clump: six-sphere tuber of Table 1; sphere: one sphere of the same mass.");
  prm.declare_entry("seed", "1", Patterns::Integer(0),
                    "Seed of the tuber masses and orientations.");
  prm.declare_entry("tuber material", "", Required(Patterns::Anything()),
                    "Material of the tubers (Materials/names).");
  prm.declare_entry("belt material", "", Required(Patterns::Anything()),
                    "Material of the rods and side walls.");
  prm.declare_entry("plate material", "", Required(Patterns::Anything()),
                    "Material of the impact plate.");
  prm.declare_entry("box material", "", Required(Patterns::Anything()),
                    "Material of the retention box.");
  declare_geometry(prm);
  declare_compliant_belt(prm);
  prm.leave_subsection();
}

Paper1RigSpec Paper1RigSpec::parse_parameters(Section& s)
{
  Paper1RigSpec r;
  s.enter("Paper1 rig");
  r.enabled = s.boolean("enable");
  if (!r.enabled) // the keys of a machine that is off are not read (nor required)
  {
    s.leave();
    return r;
  }
  r.belt_speed = s.real("belt speed");
  r.belt_slip = s.real("belt slip");
  r.head_angle_deg = s.real("head angle");
  r.base_height = s.real("base height");
  r.potato_set = s.required_text("potato set", "a label");
  r.tuber_count = static_cast<int>(s.integer("tuber count"));
  r.tuber.mean_mass = s.real("tuber mean mass");
  r.tuber.mass_std = s.real("tuber mass std");
  r.tuber.length = s.real("tuber length");
  r.tuber.tip_radius = s.real("tuber tip radius");
  r.reference_mass = s.real("tuber reference mass");
  r.shape = s.text("tuber shape") == "sphere" ? Paper1RigSpec::Shape::sphere
                                              : Paper1RigSpec::Shape::clump;
  r.seed = static_cast<std::uint64_t>(s.integer("seed"));
  r.tuber_material = s.required_text("tuber material", "Materials/names");
  r.belt_material = s.required_text("belt material", "Materials/names");
  r.plate_material = s.required_text("plate material", "Materials/names");
  r.box_material = s.required_text("box material", "Materials/names");
  r.rod_diameter = s.real("rod diameter");
  r.rod_pitch = s.real("rod pitch");
  r.belt_width = s.real("belt width");
  r.belt_length = s.real("belt length");
  r.sprocket_radius = s.real("sprocket radius");
  r.side_wall_height = s.real("side wall height");
  r.start_delay = s.real("start delay");
  r.fill_start = s.real("fill start");
  r.fill_length = s.real("fill length");
  r.placement_gap = s.real("placement gap");
  r.plate_angle_deg = s.real("plate angle");
  r.plate_length = s.real("plate length");
  r.plate_width = s.real("plate width");
  r.plate_top_height = s.real("plate top height");
  r.plate_top_offset = s.real("plate top offset");
  r.box_length = s.real("box length");
  r.box_width = s.real("box width");
  r.box_height = s.real("box height");
  r.box_floor_height = s.real("box floor height");
  r.box_overhang = s.real("box overhang");
  r.check_interval = s.real("check interval");
  if (r.enabled)
  {
    parse_compliant_belt(s, r);
    if (!(r.tuber.mass_std < 0.5 * r.tuber.mean_mass))
      throw InputError(s.path("tuber mass std") + " = " + s.text("tuber mass std") +
                       " must be below half the mean mass (" + s.text("tuber mean mass") + ")");
    if (!(r.tuber.length > 2 * r.tuber.tip_radius))
      throw InputError(s.path("tuber length") + " = " + s.text("tuber length") +
                       " must exceed twice the tip radius (" + s.text("tuber tip radius") + ")");
    if (!(r.rod_pitch > r.rod_diameter))
      throw InputError(s.path("rod pitch") + " = " + s.text("rod pitch") +
                       " must exceed the rod diameter (" + s.text("rod diameter") + ")");
    if (r.fill_start + r.fill_length > r.belt_length)
      throw InputError(s.path("fill length") + " = " + s.text("fill length") +
                       " plus fill start (" + s.text("fill start") + ") exceeds the belt length (" +
                       s.text("belt length") + ")");
    const double tail_z = r.base_height - r.belt_length * std::sin(rad(r.head_angle_deg));
    if (tail_z - r.sprocket_radius <= 0)
      throw InputError(s.path("belt length") + " = " + s.text("belt length") +
                       ": at a head angle of " + s.text("head angle") +
                       " deg the tail sprocket would be below the floor");
    if (r.plate_top_height >= r.base_height)
      throw InputError(s.path("plate top height") + " = " + s.text("plate top height") +
                       " must be below the base height (" + s.text("base height") + ")");
  }
  s.leave();
  return r;
}
} // namespace tuberflow::apps
