#include "machines/paper2_separator/separator_spec.h"
#include "util/angles.h"

#include <cmath>

namespace tuberflow::apps
{
using prm::ParameterHandler;
namespace Patterns = prm::Patterns;
namespace
{
using util::rad;

/// The lift chain, the overburden and its blades.
void declare_geometry(ParameterHandler& prm)
{
  prm.declare_entry("bar diameter", "", Required(Patterns::Double(0.002, 0.05)),
                    "Lift chain bar diameter [m].");
  prm.declare_entry("bar pitch", "", Required(Patterns::Double(0.005, 0.2)),
      "Lift chain bar spacing [m]; rounded so that the chain closes; the gap between bars "
      "(pitch - diameter) must let a soil sphere (10 mm) through.");
  prm.declare_entry("chain length", "", Required(Patterns::Double(0.2, 10)),
      "Distance of the lift chain's tail (inlet) and head (outlet) sprocket axes [m].");
  prm.declare_entry("chain width", "", Required(Patterns::Double(0.05, 3)),
      "Bar length = clear width between the side walls [m]; the agglomerate is 0.15 m wide.");
  prm.declare_entry("sprocket radius", "", Required(Patterns::Double(0.01, 0.5)),
                    "Pitch radius of the lift chain sprockets [m].");
  prm.declare_entry("side wall height", "", Required(Patterns::Double(0.02, 2)),
                    "The side walls reach this far above the bar centre line [m].");
  prm.declare_entry("overburden inlet", "", Required(Patterns::Double(0, 10)),
      "x of the overburden inlet sprocket axis, measured from the tail sprocket axis [m].");
  prm.declare_entry("overburden length", "", Required(Patterns::Double(0.05, 10)),
      "Distance of the overburden's inlet and outlet sprocket axes (the blades' straight "
      "run above the chain) [m].");
  prm.declare_entry("overburden radius", "", Required(Patterns::Double(0.01, 1)),
      "R: radius of the blade roots about the overburden sprocket axes [m] (omega = v_b / R).");
  prm.declare_entry("blade clearance", "", Required(Patterns::Double(0.005, 0.5)),
      "Gap between the tooth tips of a lower blade and the bar tops [m]. The blades are rigid "
      "here and carry the potatoes up the chain (Sec. 2.1, \"sandwiched\"): below a lying "
      "potato's thickness (60-75 mm) but above its half, so that they push without pinching.");
  prm.declare_entry("blade height", "", Required(Patterns::Double(0.005, 0.5)),
                    "Blade body, root to tooth bases [m].");
  prm.declare_entry("tooth height", "", Required(Patterns::Double(0.002, 0.2)),
                    "Height of the rack's teeth [m].");
  prm.declare_entry("tooth pitch", "", Required(Patterns::Double(0.005, 0.5)),
                    "Tooth spacing across the blade [m].");
  prm.declare_entry("tooth width fraction", "", Required(Patterns::Double(0.05, 1)),
      "Rectangular and oblique teeth: width / pitch [-] (triangular teeth span the pitch).");
  prm.declare_entry("oblique tooth angle", "", Required(Patterns::Double(0, 60)),
                    "Oblique rack: slant of the teeth from the radial direction [deg].");
  prm.declare_entry("blade side gap", "", Required(Patterns::Double(0, 0.1)),
                    "Gap between a blade's ends and the side walls [m].");
  prm.declare_entry("blade spacing", "", Required(Patterns::Double(0.02, 5)),
      "Distance of successive blades along their path [m]; rounded so that the loop closes.");
  prm.declare_entry("blade phase", "0", Patterns::Double(0, 5),
      "Every blade starts this far further along its loop than blade k at k x spacing from the "
      "inlet sprocket's top [m], in [0, 5]; 0: blade 0 starts there (e.g. to start a coupled "
      "case with no blade inside the agglomerate).");
  prm.declare_entry("clear blades at start", "false", Patterns::Bool(),
      "true: the soil spheres touching a blade at t = 0 leave the run before the first step "
      "(with their bonds; summary.json soil.cleared_at_start), since the lower blades start "
      "inside the agglomerate (full device: about 700 spheres in 3 blades), which a rubber "
      "blade cannot take; false: they stay and the blades push them out in the first steps.");
  prm.declare_entry("blade surface file", "", Patterns::Anything(),
      "Empty: every blade is the rack's toothed profile (a sheet without thickness). Else an STL "
      "file (relative to this .prm) of every blade's surface in the blade's body frame: parked "
      "on the inlet sprocket's top, root at overburden radius above its axis, pointing away from "
      "it (+z), across y; it must lie within the blade's reach (overburden radius to overburden "
      "radius + blade height + tooth height from the axis) and between the side walls. Used for "
      "rubber blades coupled to FEM parts (section Coupling; inputs/paper2/README.md).");
}

/// The collection device, the placement of the agglomerate and the sensors.
void declare_collector_and_sensors(ParameterHandler& prm)
{
  prm.declare_entry("collector depth", "", Required(Patterns::Double(0.05, 3)),
                    "Floor of the collection device below the head sprocket axis, vertical [m].");
  prm.declare_entry("collector back", "", Required(Patterns::Double(0, 3)),
      "Back wall of the collection device behind the head sprocket axis, horizontal [m].");
  prm.declare_entry("collector front", "", Required(Patterns::Double(0.05, 3)),
      "Front wall of the collection device ahead of the head sprocket axis, horizontal [m].");
  prm.declare_entry("collector width", "", Required(Patterns::Double(0.05, 3)),
                    "Inside width of the collection device [m].");
  prm.declare_entry("collector height", "", Required(Patterns::Double(0.02, 3)),
                    "Wall height of the collection device [m].");
  prm.declare_entry("agglomerate start", "", Required(Patterns::Double(-1, 10)),
      "The agglomerate file's x = 0 is placed at this x (from the tail sprocket axis) [m].");
  prm.declare_entry("placement gap", "", Required(Patterns::Double(0, 0.1)),
      "The agglomerate file's floor z = 0 is placed this far above the bar tops [m].");
  prm.declare_entry(
      "feed at chain speed", "false", Patterns::Bool(),
      "true: the agglomerate arrives moving with the chain (every imported sphere and "
      "potato gets v_c along x, as if fed onto the moving chain by the shovel); false: it "
      "is at rest and the chain, moving from t = 0, jerks it along (this breaks bonds "
      "within the first 0.1 s).");
  prm.declare_entry("removal depth", "", Required(Patterns::Double(0.001, 0.5)),
      "A soil centre this far below the bottom of the upper strand's bars (upstream of the "
      "collection device) has fallen through the chain and counts as removed [m].");
  prm.declare_entry("delete removed soil", "false", Patterns::Bool(),
                    "true: a soil sphere is taken out of the run once it counts as removed, at "
                    "the next neighbour-list rebuild (a DEM sink over the removal region, "
                    "SolverParameters::sinks), so that the spheres falling through the chain no "
                    "longer drive the rebuilds; false: it falls on until it leaves the simulation "
                    "box.");
  prm.declare_entry("check interval", "0.002", Patterns::Double(1e-5, 1),
                    "Simulated time between sensor checks (removed soil, collected potatoes) [s].");
  prm.declare_entry("settle time", "", Required(Patterns::Double(0, 10)),
      "The run continues this long after the last potato is in the collection device [s].");
  prm.declare_entry("time series interval", "0.01", Patterns::Double(1e-4, 10),
                    "Simulated time between rows of separator_timeseries.csv [s].");
}

/// The checks of an enabled separator across keys.
void check(Section& s, const Paper2SeparatorSpec& r)
{
  auto fail = [&](const std::string& key, const std::string& why)
  { throw InputError(s.path(key) + " = " + s.text(key) + ": " + why); };
  if (r.agglomerate_file.empty())
    fail("agglomerate file", "must name the agglomerate checkpoint (tuberflow agglomerate)");
  if (!(r.bar_pitch > r.bar_diameter))
    fail("bar pitch", "must exceed the bar diameter (" + s.text("bar diameter") + ")");
  if (r.overburden_inlet + r.overburden_length > r.chain_length + r.sprocket_radius)
    fail("overburden length", "plus overburden inlet (" + s.text("overburden inlet") +
                                  ") must not reach beyond the head sprocket (chain length " +
                                  s.text("chain length") + " + sprocket radius)");
  if (!(r.chain_width > 2 * r.blade_side_gap + r.tooth_pitch))
    fail("blade side gap",
         "leaves no room for one tooth across the chain width (" + s.text("chain width") + ")");
  if (r.rack_type != RackType::triangular &&
      r.tooth_width_fraction * r.tooth_pitch + r.tooth_height *
                                                   std::tan(rad(r.oblique_tooth_angle_deg)) *
                                                   (r.rack_type == RackType::oblique ? 1.0 : 0.0) >
          r.tooth_pitch)
    fail("tooth width fraction", "with the oblique slant (" + s.text("oblique tooth angle") +
                                     " deg) the teeth would overlap their neighbours");
  if (r.collector_width < r.chain_width)
    fail("collector width", "must be at least the chain width (" + s.text("chain width") + ")");
  if (r.collector_height >= r.collector_depth)
    fail("collector height", "must be below the collector depth (" + s.text("collector depth") +
                                 "): the device's top stays below the head axis");
}
} // namespace

const char* rack_name(RackType t)
{
  switch (t)
  {
  case RackType::triangular:
    return "triangular";
  case RackType::rectangular:
    return "rectangular";
  case RackType::oblique:
    return "oblique";
  }
  return "?";
}

void Paper2SeparatorSpec::declare_parameters(ParameterHandler& prm)
{
  prm.enter_subsection("Paper2 separator");
  prm.declare_entry(
      "enable", "false", Patterns::Bool(),
      "Generate the Paper 2 soil-crushing and separating device (lift chain, overburden "
      "rotating plate, side walls, collection device) for `tuberflow separator`.");
  prm.declare_entry(
      "agglomerate file", "", Patterns::Anything(),
      "Checkpoint (HDF5) of the potato-soil agglomerate (`tuberflow agglomerate`), relative "
      "to this .prm; its frame: trough floor z = 0, x in [0, length], y centred.");
  prm.declare_entry("tilt angle", "", Required(Patterns::Double(0, 75)),
      "theta: tilt of the device = of the lift chain [deg] (Tables 4-6: 30 to 60); applied "
      "by turning gravity, g = 9.81 (-sin theta, 0, -cos theta) m/s^2 in the device frame.");
  prm.declare_entry("blade speed", "", Required(Patterns::Double(0.05, 3)),
      "v_b: translational speed of the lower blades [m/s] (Tables 4-6: 0.4 to 0.8); their "
      "half turn at the inlet runs at omega = v_b / R (Sec. 2.2.4).");
  prm.declare_entry("chain speed", "", Required(Patterns::Double(0.01, 3)),
                    "v_c: lift chain bar line speed [m/s] (Tables 4-6: 0.151 to 0.453).");
  prm.declare_entry("rack type", "", RequiredSelection("triangular|rectangular|oblique"),
                    "Tooth shape of the blades' racks (Figure 8; Table 4 runs 1-3).");
  prm.declare_entry("soil material", "", Required(Patterns::Anything()),
                    "Material of the soil spheres (Materials/names).");
  prm.declare_entry("potato material", "", Required(Patterns::Anything()), "Material of the potatoes.");
  prm.declare_entry("chain material", "", Required(Patterns::Anything()),
                    "Material of the lift chain bars (65Mn).");
  prm.declare_entry("blade material", "", Required(Patterns::Anything()),
                    "Material of the blades (rubber, Sec. 2.2.3).");
  prm.declare_entry("frame material", "", Required(Patterns::Anything()),
                    "Material of the side walls and the collection device (65Mn).");
  declare_geometry(prm);
  declare_collector_and_sensors(prm);
  prm.leave_subsection();
}

Paper2SeparatorSpec Paper2SeparatorSpec::parse_parameters(Section& s)
{
  Paper2SeparatorSpec r;
  s.enter("Paper2 separator");
  r.enabled = s.boolean("enable");
  if (!r.enabled) // the keys of a machine that is off are not read (nor required)
  {
    s.leave();
    return r;
  }
  r.agglomerate_file = s.text("agglomerate file");
  r.tilt_angle_deg = s.real("tilt angle");
  r.blade_speed = s.real("blade speed");
  r.chain_speed = s.real("chain speed");
  const std::string rack = s.required_text("rack type", "triangular|rectangular|oblique");
  r.rack_type = rack == "triangular"    ? RackType::triangular
                : rack == "rectangular" ? RackType::rectangular
                                        : RackType::oblique;
  r.soil_material = s.required_text("soil material", "Materials/names");
  r.potato_material = s.required_text("potato material", "Materials/names");
  r.chain_material = s.required_text("chain material", "Materials/names");
  r.blade_material = s.required_text("blade material", "Materials/names");
  r.frame_material = s.required_text("frame material", "Materials/names");
  r.bar_diameter = s.real("bar diameter");
  r.bar_pitch = s.real("bar pitch");
  r.chain_length = s.real("chain length");
  r.chain_width = s.real("chain width");
  r.sprocket_radius = s.real("sprocket radius");
  r.side_wall_height = s.real("side wall height");
  r.overburden_inlet = s.real("overburden inlet");
  r.overburden_length = s.real("overburden length");
  r.overburden_radius = s.real("overburden radius");
  r.blade_clearance = s.real("blade clearance");
  r.blade_height = s.real("blade height");
  r.tooth_height = s.real("tooth height");
  r.tooth_pitch = s.real("tooth pitch");
  r.tooth_width_fraction = s.real("tooth width fraction");
  r.oblique_tooth_angle_deg = s.real("oblique tooth angle");
  r.blade_side_gap = s.real("blade side gap");
  r.blade_spacing = s.real("blade spacing");
  r.blade_surface_file = s.text("blade surface file");
  r.blade_phase = s.real("blade phase");
  r.clear_blades_at_start = s.boolean("clear blades at start");
  r.collector_depth = s.real("collector depth");
  r.collector_back = s.real("collector back");
  r.collector_front = s.real("collector front");
  r.collector_height = s.real("collector height");
  r.collector_width = s.real("collector width");
  r.agglomerate_start = s.real("agglomerate start");
  r.placement_gap = s.real("placement gap");
  r.feed_at_chain_speed = s.boolean("feed at chain speed");
  r.removal_depth = s.real("removal depth");
  r.delete_removed_soil = s.boolean("delete removed soil");
  r.check_interval = s.real("check interval");
  r.settle_time = s.real("settle time");
  r.time_series_interval = s.real("time series interval");
  if (r.enabled)
    check(s, r);
  s.leave();
  return r;
}
} // namespace tuberflow::apps
