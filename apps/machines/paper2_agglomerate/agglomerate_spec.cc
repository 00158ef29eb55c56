#include "machines/paper2_agglomerate/agglomerate_spec.h"
#include "util/text.h"

#include <sstream>

namespace tuberflow::apps
{
using prm::ParameterHandler;
namespace Patterns = prm::Patterns;
namespace
{
using util::num;

/// The trough, the fill and the materials.
void declare_fill(ParameterHandler& prm)
{
  prm.declare_entry("trough length", "", Required(Patterns::Double(0.02, 10)),
      "Inside length of the soil trough along x [m] (Sec. 2.2.2: 700 mm). Frame: x in "
      "[0, length].");
  prm.declare_entry("trough width", "", Required(Patterns::Double(0.02, 5)),
      "Inside width along y [m] (Sec. 2.2.2: 150 mm). Frame: y in [-width/2, width/2].");
  prm.declare_entry("trough height", "", Required(Patterns::Double(0.02, 5)),
                    "Height of the fill region above the floor z = 0 [m]: soil and potatoes are "
                    "placed below it (the side walls are unbounded planes).");
  prm.declare_entry("soil count", "", Required(Patterns::Integer(1, 10000000)),
                    "Number of soil spheres (Sec. 2.2.2: 12,732).");
  prm.declare_entry("soil radius", "", Required(Patterns::Double(1e-4, 0.1)),
                    "Physical radius of the soil spheres [m] (Sec. 2.2.2: 5 mm; the contact radius "
                    "5.5 mm is Bonds/contact radius ratio).");
  prm.declare_entry("placement gap", "", Required(Patterns::Double(0.01, 2)),
                    "Gap between neighbouring lattice sites relative to the soil radius [-]; sites "
                    "are jittered by up to gap R / 4 per axis, so no two spheres overlap.");
  prm.declare_entry("potato count", "", Required(Patterns::Integer(0, 1000)), "Potatoes (Sec. 2.2.2: 4).");
  prm.declare_entry("potato mass min", "", Required(Patterns::Double(0.001, 5)),
                    "Potato masses are uniform in [min, max] [kg] (Sec. 2.2.2: 0.4-0.6 kg).");
  prm.declare_entry("potato mass max", "", Required(Patterns::Double(0.001, 5)),
                    "Upper end of the potato masses [kg] (>= potato mass min).");
  prm.declare_entry("potato height fraction", "", Required(Patterns::Double(0, 1)),
      "Potato centres are placed at this fraction of the soil's estimated fill height "
      "(at least high enough to clear the floor) [-].");
  prm.declare_entry("tuber length", "", Required(Patterns::Double(0.01, 0.5)),
                    "Length of the Paper 1 six-sphere tuber at the reference mass [m] (Paper 1, "
                    "Table 1: 74.8 mm); each potato is this clump scaled to its mass.");
  prm.declare_entry("tuber tip radius", "", Required(Patterns::Double(0.002, 0.2)),
                    "Tip radius at the reference mass [m] (Paper 1, Table 1: 21.4 mm).");
  prm.declare_entry("tuber reference mass", "", Required(Patterns::Double(0.001, 5)),
      "Mass at which tuber length and tip radius hold [kg] (Paper 1, Table 1: 119.9 g).");
  prm.declare_entry("seed", "1", Patterns::Integer(0),
                    "Seed of the lattice jitter, potato masses and orientations.");
  prm.declare_entry("soil material", "", Required(Patterns::Anything()),
                    "Material of the soil spheres (Materials/names).");
  prm.declare_entry("potato material", "", Required(Patterns::Anything()), "Material of the potatoes.");
  prm.declare_entry("trough material", "", Required(Patterns::Anything()),
                    "Material of the trough's floor and side walls.");
  prm.declare_entry("plane material", "", Required(Patterns::Anything()),
                    "Material of the load plane.");
}

/// The stages: settle, compress with the servo, release, relax, bond.
void declare_stages(ParameterHandler& prm)
{
  prm.declare_entry("settle time", "", Required(Patterns::Double(0, 100)),
      "Stage 1: the placed soil and potatoes settle under gravity for this long [s].");
  prm.declare_entry("load force", "", Required(Patterns::Double(1e-3, 1e8)),
                    "Stage 2: target force of the load plane on the bed [N] (Sec. 2.2.2: 1 atm x "
                    "plane area = 10,639 N; 101,325 Pa x 0.7 m x 0.15 m = 10,639 N).");
  prm.declare_entry("servo gain", "", Required(Patterns::Double(1e-12, 10)),
                    "g in v = clip(g (F_target - F), -v_max, v_max) [m/(s N)] (dem/servo.h); the "
                    "force error decays with time constant 1 / (g K) for a bed of stiffness K.");
  prm.declare_entry("servo max speed", "", Required(Patterns::Double(1e-6, 10)),
                    "v_max, the plane's speed limit [m/s].");
  prm.declare_entry("force filter time", "", Required(Patterns::Double(0, 1)),
                    "tau of the first-order low-pass filter on the measured plane force, F_f += "
                    "(dt / max(tau, dt)) (F - F_f) [s]; the servo and the hold criterion use F_f "
                    "(the instantaneous force of a dense bed fluctuates by tens of percent).");
  prm.declare_entry("plane clearance", "", Required(Patterns::Double(0, 1)),
      "At the start of stage 2 the plane is placed this far above the highest sphere [m].");
  prm.declare_entry("load tolerance", "", Required(Patterns::Double(1e-6, 1)),
                    "Stage 2 ends when |F - F_target| / F_target stays below this [-] ...");
  prm.declare_entry("hold time", "", Required(Patterns::Double(0, 100)),
      "... continuously for this long [s]; then stage 3 bonds the pairs (Bonds section).");
  prm.declare_entry("max compression time", "", Required(Patterns::Double(1e-6, 1000)),
                    "Stage 2 gives up after this long [s]: bonds form anyway, with a warning and "
                    "load_reached = false in summary.json.");
  prm.declare_entry("release speed", "", Required(Patterns::Double(1e-6, 100)),
      "Stage 4: after bonding the plane is withdrawn upwards at this speed [m/s] ...");
  prm.declare_entry("relax time", "", Required(Patterns::Double(0, 100)),
                    "... while the bonded bed relaxes for this long [s]; the final state is "
                    "agglomerate.h5.");
  prm.declare_entry("bond moment", "under load",
                    Patterns::Selection("under load|after release|before compression"),
                    "When stage 3 bonds: before compression = in the settled bed, which is then "
                    "compressed, held, released and relaxed with its bonds (those that cannot "
                    "follow break); under load = at the end of the hold, then the plane is "
                    "withdrawn and the bed relaxes (relax time); after release = the plane is "
                    "withdrawn and the bed relaxes first (relax time), the bonds form in the "
                    "relaxed, compacted bed, which then relaxes for bonded relax time.");
  prm.declare_entry("bonded relax time", "", Required(Patterns::Double(0, 100)),
                    "bond moment = after release: relaxation after bonding [s].");
  prm.declare_entry(
      "soil-soil bond rule", "contact reach", Patterns::Selection("contact reach|compaction"),
      "Which soil-soil pairs bond: contact reach = every pair within the Bonds formation "
      "distance (contact radius ratio x (R_a + R_b) + formation gap); compaction = the pairs "
      "touching when the bonds form (needs bond moment = after release and Contact model/normal "
      "force = hertz) that the load pressed together with a Hertz force 4/3 E* sqrt(R*) "
      "delta^(3/2) of at least compaction force ratio x sigma_c pi R_B^2 (the bond's tensile "
      "strength, Bonds/soil-soil) at the end of the hold. Potato-soil pairs always bond by "
      "contact reach.");
  prm.declare_entry("compaction force ratio", "1", Patterns::Double(),
                    "soil-soil bond rule = compaction: the compaction force threshold F_c / "
                    "(sigma_c pi R_B^2) [-], in (0, 1000] (1: the bond's own tensile strength).");
  prm.declare_entry("stage states", "false", Patterns::Bool(),
                    "true: also write the bed at the stage ends, DIR/settled.h5 (end of the "
                    "settling), DIR/compressed.h5 (end of the hold) and DIR/released.h5 (after the "
                    "release and relaxation, before bonding after release), dem checkpoints for "
                    "inputs/paper2/bond_rules.py (`tuberflow agglomerate --stage-states`).");
  prm.declare_entry("time series interval", "0.002", Patterns::Double(1e-6, 10),
                    "Simulated time between rows of timeseries.csv [s].");
}
} // namespace

void Paper2AgglomerateSpec::declare_parameters(ParameterHandler& prm)
{
  prm.enter_subsection("Paper2 agglomerate");
  prm.declare_entry(
      "enable", "false", Patterns::Bool(),
      "Generate the Paper 2 potato-soil agglomerate (trough, soil, potatoes, servo load "
      "plane, bonds): `tuberflow agglomerate`. Sets the domain itself; Insertion entries "
      "are not used, Walls entries are added to the trough's.");
  declare_fill(prm);
  declare_stages(prm);
  prm.leave_subsection();
}

Paper2AgglomerateSpec Paper2AgglomerateSpec::parse_parameters(Section& s)
{
  Paper2AgglomerateSpec a;
  s.enter("Paper2 agglomerate");
  a.enabled = s.boolean("enable");
  if (!a.enabled) // the keys of a machine that is off are not read (nor required)
  {
    s.leave();
    return a;
  }
  a.trough_length = s.real("trough length");
  a.trough_width = s.real("trough width");
  a.trough_height = s.real("trough height");
  a.soil_count = s.integer("soil count");
  a.soil_radius = s.real("soil radius");
  a.placement_gap = s.real("placement gap");
  a.potato_count = static_cast<int>(s.integer("potato count"));
  a.potato_mass_min = s.real("potato mass min");
  a.potato_mass_max = s.real("potato mass max");
  a.potato_height_fraction = s.real("potato height fraction");
  a.tuber_length = s.real("tuber length");
  a.tuber_tip_radius = s.real("tuber tip radius");
  a.tuber_reference_mass = s.real("tuber reference mass");
  a.seed = static_cast<std::uint64_t>(s.integer("seed"));
  a.soil_material = s.required_text("soil material", "Materials/names");
  a.potato_material = s.required_text("potato material", "Materials/names");
  a.trough_material = s.required_text("trough material", "Materials/names");
  a.plane_material = s.required_text("plane material", "Materials/names");
  a.settle_time = s.real("settle time");
  a.load_force = s.real("load force");
  a.servo_gain = s.real("servo gain");
  a.servo_max_speed = s.real("servo max speed");
  a.force_filter_time = s.real("force filter time");
  a.plane_clearance = s.real("plane clearance");
  a.load_tolerance = s.real("load tolerance");
  a.hold_time = s.real("hold time");
  a.max_compression_time = s.real("max compression time");
  a.release_speed = s.real("release speed");
  a.relax_time = s.real("relax time");
  const std::string moment = s.text("bond moment");
  a.bond_moment = moment == "under load"           ? BondMoment::under_load
                  : moment == "before compression" ? BondMoment::before_compression
                                                   : BondMoment::after_release;
  a.bonded_relax_time = s.real("bonded relax time");
  a.soil_bond_rule = s.text("soil-soil bond rule") == "compaction" ? SoilBondRule::compaction
                                                                   : SoilBondRule::contact_reach;
  a.compaction_force_ratio = s.in_range("compaction force ratio", 0, 1e3, true, false);
  a.stage_states = s.boolean("stage states");
  a.time_series_interval = s.real("time series interval");
  if (a.enabled)
  {
    if (a.potato_mass_min > a.potato_mass_max)
      throw InputError(s.path("potato mass max") + " = " + s.text("potato mass max") +
                       " must be >= " + s.path("potato mass min") + " = " +
                       s.text("potato mass min"));
    if (!(a.tuber_length > 2 * a.tuber_tip_radius))
      throw InputError(s.path("tuber length") + " = " + s.text("tuber length") +
                       " must exceed twice the tip radius (" + s.text("tuber tip radius") + ")");
    if (a.soil_bond_rule == SoilBondRule::compaction && a.bond_moment != BondMoment::after_release)
      throw InputError(s.path("soil-soil bond rule") + " = compaction needs " +
                       s.path("bond moment") + " = after release (is " + moment +
                       "): the pairs are chosen under the load and bonded after the release");
    const double d = 2 * a.soil_radius * (1 + a.placement_gap);
    if (a.trough_width < d || a.trough_length < d || a.trough_height < d)
      throw InputError(s.path("soil radius") + " = " + s.text("soil radius") +
                       ": a soil sphere with its placement gap (" + num(d) +
                       " m) does not fit in the trough (length, width, height " +
                       s.text("trough length") + ", " + s.text("trough width") + ", " +
                       s.text("trough height") + " m)");
  }
  s.leave();
  return a;
}

const char* Paper2AgglomerateSpec::name(BondMoment m)
{
  switch (m)
  {
  case BondMoment::under_load:
    return "under load";
  case BondMoment::after_release:
    return "after release";
  default:
    return "before compression";
  }
}
} // namespace tuberflow::apps
