#include "case_setup.h"

#include "cli.h"
#include "dem/material.h"
#include "util/prm_reader.h"
#include "prm_util.h"


#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <random>
#include <set>

namespace tuberflow::apps
{
using prm::ParameterHandler;
namespace Patterns = prm::Patterns;

namespace
{
constexpr double pi = 3.14159265358979323846;
const std::string vec3_pattern_doc = " (three comma-separated numbers)";

/// The names of the named entities; the declaration depends on them.
struct Names
{
  std::vector<std::string> materials, walls, insertions;
  std::map<std::string, std::vector<std::string>> segments; ///< per wall
  bool operator==(const Names& o) const
  {
    return materials == o.materials && walls == o.walls && insertions == o.insertions &&
           segments == o.segments;
  }
};

void declare_vec(ParameterHandler& prm, const std::string& key, const std::string& def,
                 const std::string& doc)
{
  prm.declare_entry(key, def, Patterns::List(Patterns::Double(), 3, 3), doc + vec3_pattern_doc);
}

std::string selection(const std::vector<std::string>& names)
{
  std::string s;
  for (const auto& n : names)
    s += (s.empty() ? "" : "|") + n;
  return s.empty() ? std::string("(none defined)") : s;
}

void declare_motion(ParameterHandler& prm, const std::vector<std::string>& segments)
{
  prm.enter_subsection("Motion");
  prm.declare_entry("type", "static", Patterns::Selection("static|translation|rotation|sequence|chain"),
                    "Prescribed motion: static; translation (constant velocity); rotation (about a "
                    "fixed axis); sequence (the named segments one after another, e.g. rotate "
                    "then translate); chain (carried along a closed sprocket chain path).");
  prm.declare_entry("start time", "0", Patterns::Double(0), "Time the motion starts [s].");
  declare_vec(prm, "velocity", "0, 0, 0", "translation: velocity [m/s]");
  declare_vec(prm, "axis point", "0, 0, 0", "rotation: a point on the rotation axis [m]");
  declare_vec(prm, "axis direction", "0, 0, 1", "rotation: direction of the axis (normalised)");
  prm.declare_entry("angular speed", "0", Patterns::Double(),
                    "rotation: angular speed, right-handed about the axis [rad/s]");
  declare_vec(prm, "surface velocity", "0, 0, 0",
              "conveyor: tangential velocity of the wall surface, added to the motion [m/s]");
  prm.declare_entry("segments", "", Patterns::List(Patterns::Anything()),
                    "sequence: names of the motion segments, applied in this order");
  prm.declare_entry("cyclic", "false", Patterns::Bool(), "sequence: repeat the segments forever");
  declare_vec(prm, "sprocket centre 1", "0, 0, 0", "chain: centre of the first sprocket [m]");
  declare_vec(prm, "sprocket centre 2", "1, 0, 0", "chain: centre of the second sprocket [m]");
  declare_vec(prm, "chain plane normal", "0, 1, 0", "chain: normal of the plane of the chain");
  prm.declare_entry("sprocket radius", "0.1", Patterns::Double(0), "chain: pitch radius [m]");
  prm.declare_entry("chain speed", "0", Patterns::Double(), "chain: speed along the path [m/s]");
  prm.declare_entry("phase", "0", Patterns::Double(),
                    "chain: arc length of the part's position on the path at the start [m]; the "
                    "geometry is given relative to that point");
  for (const auto& s : segments)
  {
    prm.enter_subsection(s);
    prm.declare_entry("type", "rest", Patterns::Selection("rest|translate|rotate"), "Segment kind.");
    prm.declare_entry("duration", "inf", Patterns::Anything(),
                      "Duration [s] (> 0), or inf for the last segment");
    declare_vec(prm, "velocity", "0, 0, 0", "translate: velocity [m/s]");
    declare_vec(prm, "axis point", "0, 0, 0", "rotate: point on the axis, body coordinates [m]");
    declare_vec(prm, "axis direction", "0, 0, 1", "rotate: axis direction, body coordinates");
    prm.declare_entry("angular speed", "0", Patterns::Double(), "rotate: angular speed [rad/s]");
    prm.leave_subsection();
  }
  prm.leave_subsection();
}

void declare_all(ParameterHandler& prm, const Names& names)
{
  declare_rig(prm);
  declare_agglomerate(prm);
  declare_separator(prm);
  prm.enter_subsection("Simulation");
  prm.declare_entry("end time", "1", Patterns::Double(0), "Simulated time [s] (> 0).");
  prm.declare_entry("time step", "0", Patterns::Double(0),
                    "Time step [s]; 0 chooses `Rayleigh fraction` x the Rayleigh time of the "
                    "smallest particle.");
  prm.declare_entry("Rayleigh fraction", "0.2", Patterns::Double(0, 1),
                    "Time step as a fraction of the Rayleigh time, in (0, 1] [-].");
  declare_vec(prm, "gravity", "0, 0, -9.81",
              "Gravitational acceleration [m/s^2], any direction (tilt a machine by turning it)");
  prm.declare_entry("warm-up steps", "0", Patterns::Integer(0),
                    "Steps excluded from the throughput figure in summary.json (benchmarks).");
  prm.leave_subsection();

  prm.enter_subsection("Domain");
  declare_vec(prm, "lower corner", "-1, -1, -1", "Lower corner of the simulation box [m]");
  declare_vec(prm, "upper corner", "1, 1, 1", "Upper corner of the simulation box [m]");
  prm.declare_entry("periodic", "false, false, false", Patterns::List(Patterns::Bool(), 3, 3),
                    "Periodic in x, y, z. Particles leaving a non-periodic side are removed.");
  prm.leave_subsection();

  prm.enter_subsection("Neighbour search");
  prm.declare_entry("skin", "0.001", Patterns::Double(0),
                    "Verlet skin [m] (> 0): lists are rebuilt when a particle moved skin/2.");
  prm.leave_subsection();

  prm.enter_subsection("Parallel");
  prm.declare_entry("balance interval", "1000", Patterns::Integer(0),
                    "Steps between load-balance checks (0: balance only at start).");
  prm.declare_entry("balance tolerance", "1.1", Patterns::Double(1),
                    "Rebalance when the largest rank load exceeds this multiple of the mean [-].");
  prm.declare_entry("balance weight", "particles", Patterns::Selection("particles|contacts"),
                    "Load measure: particle count, or 1 + contacts per particle (the force-loop cost).");
  prm.leave_subsection();

  prm.enter_subsection("Contact model");
  prm.declare_entry("normal force", "hertz", Patterns::Selection("hertz|linear"),
                    "hertz: Hertz-Mindlin (no slip) with Tsuji damping (EDEM); linear: linear "
                    "spring-dashpot (Cundall & Strack 1979).");
  prm.declare_entry("rolling resistance", "none", Patterns::Selection("none|constant torque|epsd"),
                    "none; constant torque (Ai et al. 2011 model A); epsd: elastic-plastic "
                    "spring-dashpot (Ai et al. 2011 model C).");
  prm.declare_entry("restitution mapping", "exact", Patterns::Selection("exact|edem"),
                    "How restitution sets the damping: exact (solved for the Hertz contact so the "
                    "rebound restitution equals the input) or edem (beta = ln e / sqrt(ln^2 e + "
                    "pi^2), a few percent off for Hertz).");
  prm.declare_entry("limit normal force", "true", Patterns::Bool(),
                    "Clamp the normal force at zero (no attraction near separation).");
  prm.declare_entry("linear normal stiffness", "1e4", Patterns::Double(0),
                    "linear law: normal stiffness k_n [N/m] (> 0)");
  prm.declare_entry("linear tangential stiffness ratio", "0.2857142857142857", Patterns::Double(0),
                    "linear law: k_t / k_n [-]");
  prm.declare_entry("EPSD damping ratio", "0.3", Patterns::Double(0, 1),
                    "epsd: viscous damping ratio of the rolling dashpot [-]");
  prm.leave_subsection();

  prm.enter_subsection("Materials");
  prm.declare_entry("names", "", Patterns::List(Patterns::Anything()),
                    "Names of the materials (each gets a subsection of that name).");
  for (const auto& m : names.materials)
  {
    prm.enter_subsection(m);
    prm.declare_entry("Young's modulus", "", Patterns::Anything(), "E [Pa], > 0 (required)");
    prm.declare_entry("Poisson ratio", "", Patterns::Anything(), "nu [-], in (-1, 0.5) (required)");
    prm.declare_entry("density", "", Patterns::Anything(), "rho [kg/m^3], > 0 (required)");
    prm.declare_entry("impact law", "off", Patterns::Selection("off|table|power"),
                      "Adaptive contact model (Paper 1): off = constant E and e; table / power = "
                      "E and e of each contact set at its first touch from the effective drop "
                      "height h = v_n^2 / (2 x 9.81 m/s^2) of its normal approach speed, kept "
                      "until the contact ends. Hertz normal force only.");
    prm.declare_entry("impact table heights", "0.02, 0.5", Patterns::List(Patterns::Double(0)),
                      "table: effective drop heights h [m], ascending (interpolation linear in ln h, "
                      "constant beyond the ends; default: Paper 1, Table 1)");
    prm.declare_entry("impact table Young's moduli", "2.7e6, 5.7e6", Patterns::List(Patterns::Double(0)),
                      "table: E at those heights [Pa]");
    prm.declare_entry("impact table restitutions", "0.66, 0.56", Patterns::List(Patterns::Double(0, 1)),
                      "table: e at those heights [-]");
    prm.declare_entry("impact reference height", "0.1", Patterns::Double(0), "power: h_ref [m]");
    prm.declare_entry("impact reference Young's modulus", "4e6", Patterns::Double(0),
                      "power: E at h_ref [Pa]; E = E_ref (h / h_ref)^exponent");
    prm.declare_entry("impact Young's modulus exponent", "0", Patterns::Double(), "power: exponent [-]");
    prm.declare_entry("impact reference restitution", "0.6", Patterns::Double(0, 1),
                      "power: e at h_ref [-]; e = e_ref (h / h_ref)^exponent");
    prm.declare_entry("impact restitution exponent", "0", Patterns::Double(), "power: exponent [-]");
    prm.leave_subsection();
  }
  prm.leave_subsection();

  prm.enter_subsection("Interactions");
  for (std::size_t i = 0; i < names.materials.size(); ++i)
    for (std::size_t j = i; j < names.materials.size(); ++j)
    {
      prm.enter_subsection(names.materials[i] + "-" + names.materials[j]);
      prm.declare_entry("restitution", "", Patterns::Anything(),
                        "coefficient of restitution e [-], in (0, 1] (required for pairs that meet)");
      prm.declare_entry("friction", "", Patterns::Anything(),
                        "Coulomb sliding friction mu_s [-], >= 0 (required for pairs that meet)");
      prm.declare_entry("rolling friction", "", Patterns::Anything(),
                        "rolling resistance mu_r [-], >= 0 (required for pairs that meet)");
      prm.leave_subsection();
    }
  prm.leave_subsection();

  const std::string mats = selection(names.materials);
  prm.enter_subsection("Walls");
  prm.declare_entry("names", "", Patterns::List(Patterns::Anything()), "Names of the walls.");
  for (const auto& w : names.walls)
  {
    prm.enter_subsection(w);
    prm.declare_entry("type", "plane", Patterns::Selection("plane|plate|cylinder|box|mesh"),
                      "plane: half-space (point, normal); plate: finite two-sided rectangle "
                      "(centre, normal, u axis, half widths); cylinder: solid finite cylinder "
                      "(centre, axis, radius, half length); box: lower/upper corner, inside; "
                      "mesh: STL file (ASCII or binary), scale.");
    prm.declare_entry("material", names.materials.empty() ? "" : names.materials[0],
                      Patterns::Selection(mats), "Wall material.");
    declare_vec(prm, "point", "0, 0, 0", "plane: a point on the plane [m]");
    declare_vec(prm, "normal", "0, 0, 1", "plane/plate: normal (towards the particles for a plane)");
    declare_vec(prm, "centre", "0, 0, 0", "plate/cylinder: centre [m]");
    declare_vec(prm, "u axis", "1, 0, 0", "plate: in-plane axis u (made orthogonal to the normal)");
    prm.declare_entry("half width u", "0", Patterns::Double(0), "plate: half width along u [m]");
    prm.declare_entry("half width v", "0", Patterns::Double(0), "plate: half width along normal x u [m]");
    declare_vec(prm, "axis", "0, 1, 0", "cylinder: axis direction");
    prm.declare_entry("radius", "0", Patterns::Double(0), "cylinder: radius [m]");
    prm.declare_entry("half length", "0", Patterns::Double(0), "cylinder: half length [m]");
    declare_vec(prm, "lower corner", "0, 0, 0", "box: lower corner [m]");
    declare_vec(prm, "upper corner", "0, 0, 0", "box: upper corner [m]");
    prm.declare_entry("inside", "true", Patterns::Bool(), "box: particles inside (a container)");
    prm.declare_entry("file", "", Patterns::Anything(), "mesh: STL file (relative to the .prm)");
    prm.declare_entry("scale", "1", Patterns::Double(0), "mesh: factor from file units to m");
    const auto it = names.segments.find(w);
    declare_motion(prm, it == names.segments.end() ? std::vector<std::string>{} : it->second);
    prm.leave_subsection();
  }
  prm.leave_subsection();

  prm.enter_subsection("Insertion");
  prm.declare_entry("names", "", Patterns::List(Patterns::Anything()),
                    "Names of the insertion batches (all inserted at t = 0).");
  for (const auto& b : names.insertions)
  {
    prm.enter_subsection(b);
    prm.declare_entry("type", "lattice", Patterns::Selection("lattice|data file"),
                      "lattice: jittered lattice in a box region; data file: LAMMPS/LIGGGHTS "
                      "read_data file (Atoms: id type diameter density x y z).");
    prm.declare_entry("material", names.materials.empty() ? "" : names.materials[0],
                      Patterns::Selection(mats), "Particle material.");
    prm.declare_entry("shape", "sphere", Patterns::Selection("sphere|tuber"),
                      "sphere; tuber: Paper 1 six-sphere rigid clumps (Table 1), scaled per tuber by "
                      "its mass (Eq. 1), centres on a lattice in the region, random orientations");
    prm.declare_entry("tuber mean mass", "0.1199", Patterns::Double(0), "tuber: mean mass [kg]");
    prm.declare_entry("tuber mass std", "0.030", Patterns::Double(0), "tuber: mass standard deviation [kg]");
    prm.declare_entry("tuber length", "0.0748", Patterns::Double(0), "tuber: mean length [m]");
    prm.declare_entry("tuber tip radius", "0.0214", Patterns::Double(0), "tuber: mean tip radius [m]");
    prm.declare_entry("count", "0", Patterns::Integer(0), "lattice: number of spheres or tubers");
    prm.declare_entry("radius", "0.005", Patterns::Double(0), "lattice: mean radius [m] (> 0)");
    prm.declare_entry("radius spread", "0", Patterns::Double(0, 0.9),
                      "lattice: radii uniform in radius x [1 - spread, 1 + spread] [-]");
    declare_vec(prm, "lower corner", "0, 0, 0", "lattice: region lower corner [m]");
    declare_vec(prm, "upper corner", "0, 0, 0", "lattice: region upper corner [m]");
    declare_vec(prm, "velocity", "0, 0, 0", "lattice: initial velocity [m/s]");
    prm.declare_entry("gap", "0.2", Patterns::Double(0, 10),
                      "lattice: gap between lattice neighbours relative to the largest radius [-]");
    prm.declare_entry("seed", "1", Patterns::Integer(0), "lattice: random seed (jitter, radii)");
    prm.declare_entry("file", "", Patterns::Anything(), "data file: path (relative to the .prm)");
    prm.leave_subsection();
  }
  prm.leave_subsection();

  prm.enter_subsection("Bonds");
  prm.declare_entry("enable", "false", Patterns::Bool(),
                    "Parallel bonds (Potyondy & Cundall 2004; EDEM Hertz-Mindlin with bonding): elastic "
                    "beams glued between close particles at `formation time`, acting in addition to "
                    "the contact force and breaking for good when -F_n/A + 2|M_t| R_B/J > normal "
                    "critical stress or |F_t|/A + |M_n| R_B/J > shear critical stress (Paper 2, soil "
                    "agglomerates).");
  prm.declare_entry("soil materials", "", Patterns::List(Patterns::Anything()),
                    "Materials bonded as soil: soil-soil bonds between any two of them.");
  prm.declare_entry("potato materials", "", Patterns::List(Patterns::Anything()),
                    "Materials bonded as potato: potato-soil bonds with the soil materials (tuber "
                    "clumps bond through their member spheres); potatoes never bond to each other.");
  prm.declare_entry("formation time", "0", Patterns::Double(),
                    "Time the bonds form, once [s] (>= 0; e.g. after the agglomerate has been "
                    "compressed; after the end time: no bonds form, with a warning).");
  prm.declare_entry("formation gap", "0.0005", Patterns::Double(),
                    "A pair bonds when its centre distance is below contact radius ratio x (R_a + "
                    "R_b) + formation gap [m] (>= 0; Paper 2: 0.5 mm threshold).");
  prm.declare_entry("contact radius ratio", "1", Patterns::Double(),
                    "Contact radius / physical radius [-] (>= 1; Paper 2: 5.5 mm / 5 mm = 1.1 with "
                    "formation gap 0 bonds the spheres whose contact radii overlap).");
  for (const std::string cls : {"soil-soil", "potato-soil"})
  {
    // Paper 2 gives one set (Table 3, between soil particles); potato-soil defaults to it too.
    const std::string src = cls == "soil-soil" ? "; default Paper 2, Table 3)"
                                               : "; default Paper 2, Table 3's soil value: the "
                                                 "paper gives none for potato-soil)";
    prm.enter_subsection(cls);
    prm.declare_entry("normal stiffness per unit area", "1.7e8", Patterns::Double(),
                      "S_n [N/m^3] (> 0" + src);
    prm.declare_entry("shear stiffness per unit area", "9e7", Patterns::Double(),
                      "S_t [N/m^3] (> 0" + src);
    prm.declare_entry("normal critical stress", "45000", Patterns::Double(),
                      "sigma_c, tensile strength [Pa] (> 0" + src);
    prm.declare_entry("shear critical stress", "6000", Patterns::Double(),
                      "tau_c, shear strength [Pa] (> 0" + src);
    prm.declare_entry("bond radius multiplier", "1", Patterns::Double(),
                      "lambda: bond radius R_B = lambda x min(R_a, R_b) [-] (> 0)");
    prm.leave_subsection();
  }
  prm.leave_subsection();

  prm.enter_subsection("Output");
  prm.declare_entry("snapshot interval", "0", Patterns::Double(0),
                    "Simulated time between HDF5/XDMF particle snapshots [s]; 0: none.");
  prm.declare_entry("time series interval", "0", Patterns::Double(0),
                    "Simulated time between rows of timeseries.csv [s]; 0: every 100 steps.");
  prm.declare_entry("checkpoint interval", "0", Patterns::Double(0),
                    "Simulated time between checkpoints [s]; 0: final checkpoint only.");
  prm.declare_entry("final checkpoint", "true", Patterns::Bool(),
                    "Write checkpoint.h5 at the end (restart and state comparisons).");
  prm.declare_entry("progress interval", "2", Patterns::Double(0),
                    "Wall-clock seconds between progress lines on standard output.");
  prm.leave_subsection();
}

/// The names as parsed; segment lists only of walls already declared in this pass.
Names read_names(ParameterHandler& prm, const Names& declared)
{
  Names n;
  auto list = [&](const char* sec) {
    prm.enter_subsection(sec);
    auto v = prm::split_string_list(prm.get("names"));
    prm.leave_subsection();
    return v;
  };
  n.materials = list("Materials");
  n.walls = list("Walls");
  n.insertions = list("Insertion");
  prm.enter_subsection("Walls");
  for (const auto& w : n.walls)
  {
    if (std::find(declared.walls.begin(), declared.walls.end(), w) == declared.walls.end())
      continue;
    prm.enter_subsection(w);
    prm.enter_subsection("Motion");
    n.segments[w] = prm::split_string_list(prm.get("segments"));
    prm.leave_subsection();
    prm.leave_subsection();
  }
  prm.leave_subsection();
  return n;
}

void check_unique(const std::vector<std::string>& v, const std::string& key)
{
  std::set<std::string> s;
  for (const auto& x : v)
  {
    if (x.empty() || x.find_first_of("/-") != std::string::npos)
      throw InputError(key + ": name '" + x + "' must be non-empty and contain neither '/' nor '-'");
    if (!s.insert(x).second)
      throw InputError(key + ": name '" + x + "' appears twice");
  }
}

/// Declares and parses until the named structure is stable, then parses strictly.
void parse(ParameterHandler& prm, const std::string& file, const std::vector<std::string>& overrides)
{
  Names names;
  for (int pass = 0; pass < 8; ++pass)
  {
    prm.clear();
    declare_all(prm, names);
    prm.parse_input(file, "", /*skip_undefined=*/true);
    apply_overrides(prm, overrides, /*skip_undefined=*/true);
    Names now = read_names(prm, names);
    if (now == names)
      break;
    names = std::move(now);
  }
  check_unique(names.materials, "Materials/names");
  check_unique(names.walls, "Walls/names");
  check_unique(names.insertions, "Insertion/names");
  prm.clear();
  declare_all(prm, names);
  prm.parse_input(file, "", /*skip_undefined=*/false);
  apply_overrides(prm, overrides, /*skip_undefined=*/false);
}

std::string dir_of(const std::string& file)
{
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : file.substr(0, slash);
}

std::string resolve(const std::string& base_dir, const std::string& f)
{
  return f.empty() || f[0] == '/' ? f : base_dir + "/" + f;
}

bool file_exists(const std::string& f) { return std::ifstream(f).good(); }

std::vector<double> numbers(const std::string& list)
{
  std::vector<double> v;
  for (const auto& x : prm::split_string_list(list))
    v.push_back(std::stod(x));
  return v;
}

dem::ImpactLaw read_impact_law(Section& s)
{
  dem::ImpactLaw l;
  const std::string type = s.text("impact law");
  if (type == "off")
    return l;
  if (type == "table")
  {
    l.type = dem::ImpactLaw::Type::table;
    l.heights = numbers(s.text("impact table heights"));
    l.youngs_moduli = numbers(s.text("impact table Young's moduli"));
    l.restitutions = numbers(s.text("impact table restitutions"));
    if (l.heights.empty() || l.heights.size() != l.youngs_moduli.size() || l.heights.size() != l.restitutions.size())
      throw InputError(s.path("impact table heights") + ", Young's moduli and restitutions must be non-empty "
                       "lists of the same length (" + std::to_string(l.heights.size()) + ", " +
                       std::to_string(l.youngs_moduli.size()) + ", " + std::to_string(l.restitutions.size()) + ")");
    for (std::size_t k = 0; k < l.heights.size(); ++k)
    {
      if (!(l.heights[k] > 0) || (k > 0 && !(l.heights[k] > l.heights[k - 1])))
        throw InputError(s.path("impact table heights") + " = " + s.text("impact table heights") +
                         " must be positive and strictly ascending");
      if (!(l.youngs_moduli[k] > 0))
        throw InputError(s.path("impact table Young's moduli") + " = " + s.text("impact table Young's moduli") +
                         ": every entry must be in (0, inf)");
      if (!(l.restitutions[k] > 0))
        throw InputError(s.path("impact table restitutions") + " = " + s.text("impact table restitutions") +
                         ": every entry must be in (0, 1]");
    }
    return l;
  }
  l.type = dem::ImpactLaw::Type::power;
  l.reference_height = s.positive("impact reference height");
  l.youngs_modulus_ref = s.positive("impact reference Young's modulus");
  l.youngs_modulus_exponent = s.real("impact Young's modulus exponent");
  l.restitution_ref = s.in_range("impact reference restitution", 0, 1, true, false);
  l.restitution_exponent = s.real("impact restitution exponent");
  return l;
}
/// The Bonds section. Ranges are checked whether or not bonds are enabled; the material lists
/// only when they are.
BondSpec read_bonds(Section& s, const std::vector<std::string>& material_names, dem::BondParameters& bp)
{
  BondSpec b;
  s.enter("Bonds");
  b.enabled = s.boolean("enable");
  b.formation_time = s.in_range("formation time", 0, inf, false, true);
  const double gap = s.in_range("formation gap", 0, inf, false, true);
  const double ratio = s.in_range("contact radius ratio", 1, inf, false, true);
  std::vector<dem::BondClass> classes;
  for (const char* cls : {"soil-soil", "potato-soil"})
  {
    s.enter(cls);
    dem::BondClass k;
    k.name = std::string(cls) == "soil-soil" ? "soil_soil" : "potato_soil";
    k.normal_stiffness = s.positive("normal stiffness per unit area");
    k.shear_stiffness = s.positive("shear stiffness per unit area");
    k.normal_strength = s.positive("normal critical stress");
    k.shear_strength = s.positive("shear critical stress");
    k.radius_multiplier = s.positive("bond radius multiplier");
    classes.push_back(k);
    s.leave();
  }
  auto indices = [&](const char* key, std::vector<std::string>& names) {
    names = prm::split_string_list(s.text(key));
    std::vector<int> idx;
    std::string all;
    for (const auto& m : material_names)
      all += (all.empty() ? "" : ", ") + m;
    for (const auto& n : names)
    {
      const auto it = std::find(material_names.begin(), material_names.end(), n);
      if (it == material_names.end())
        throw InputError(s.path(key) + " = '" + s.text(key) + "': '" + n +
                         "' is not one of Materials/names (" + all + ")");
      idx.push_back(static_cast<int>(it - material_names.begin()));
    }
    return idx;
  };
  if (b.enabled)
  {
    const std::vector<int> soil = indices("soil materials", b.soil_materials);
    const std::vector<int> potato = indices("potato materials", b.potato_materials);
    if (soil.empty())
      throw InputError(s.path("soil materials") + " is empty: bonds need at least one soil material");
    for (int p : potato)
      if (std::find(soil.begin(), soil.end(), p) != soil.end())
        throw InputError(s.path("potato materials") + ": '" + material_names[p] +
                         "' is also a soil material; a material bonds either as soil or as potato");
    bp = dem::BondParameters{};
    bp.classes = classes;
    bp.formation_gap = gap;
    bp.contact_radius_ratio = ratio;
    bp.set_materials(static_cast<int>(material_names.size()));
    for (int i : soil)
    {
      for (int j : soil)
        bp.set_class(i, j, BondSpec::soil_soil);
      for (int p : potato)
        bp.set_class(p, i, BondSpec::potato_soil);
    }
  }
  s.leave();
  return b;
}
} // namespace

CaseSetup read_case(const std::string& prm_file, const std::vector<std::string>& overrides)
{
  if (!file_exists(prm_file))
    throw InputError("case file '" + prm_file + "' does not exist");
  ParameterHandler prm;
  parse(prm, prm_file, overrides);
  const std::string base = dir_of(prm_file);

  CaseSetup c;
  {
    auto slash = prm_file.find_last_of('/');
    c.name = prm_file.substr(slash == std::string::npos ? 0 : slash + 1);
    if (const auto dot = c.name.rfind('.'); dot != std::string::npos)
      c.name.resize(dot);
  }
  Section s(prm);

  s.enter("Simulation");
  c.end_time = s.positive("end time");
  c.solver.time_step = s.real("time step");
  c.rayleigh_fraction = s.in_range("Rayleigh fraction", 0, 1, true, false);
  c.solver.gravity = s.vec("gravity");
  c.warmup_steps = s.integer("warm-up steps");
  s.leave();

  s.enter("Domain");
  c.domain.lower = s.vec("lower corner");
  c.domain.upper = s.vec("upper corner");
  {
    const auto p = prm::split_string_list(s.text("periodic"));
    for (int d = 0; d < 3; ++d)
      c.domain.periodic[d] = p[d] == "true";
    for (int d = 0; d < 3; ++d)
      if (!(c.domain.upper[d] > c.domain.lower[d]))
        throw InputError("Domain/upper corner must exceed Domain/lower corner in every direction "
                         "(axis " + std::to_string(d) + ": " + std::to_string(c.domain.lower[d]) +
                         " .. " + std::to_string(c.domain.upper[d]) + ")");
  }
  s.leave();

  s.enter("Neighbour search");
  c.solver.skin = s.positive("skin");
  s.leave();

  s.enter("Parallel");
  c.solver.balance_interval = static_cast<int>(s.integer("balance interval"));
  c.solver.balance_tolerance = s.real("balance tolerance");
  c.solver.balance_weight = s.text("balance weight") == "contacts"
                                ? dem::SolverParameters::BalanceWeight::contacts
                                : dem::SolverParameters::BalanceWeight::particles;
  s.leave();

  s.enter("Contact model");
  c.solver.normal_model = s.text("normal force") == "linear" ? dem::NormalModel::linear : dem::NormalModel::hertz;
  {
    const std::string r = s.text("rolling resistance");
    c.solver.rolling_model = r == "none" ? dem::RollingModel::none
                             : r == "epsd" ? dem::RollingModel::epsd
                                           : dem::RollingModel::constant_torque;
  }
  c.restitution_mapping = s.text("restitution mapping") == "edem" ? dem::RestitutionMapping::edem
                                                                  : dem::RestitutionMapping::exact;
  c.solver.contact.limit_normal_force = s.boolean("limit normal force");
  c.solver.contact.linear_kn = s.real("linear normal stiffness");
  if (c.solver.normal_model == dem::NormalModel::linear)
    s.positive("linear normal stiffness");
  c.solver.contact.linear_kt_ratio = s.real("linear tangential stiffness ratio");
  c.solver.contact.epsd_damping_ratio = s.real("EPSD damping ratio");
  s.leave();

  s.enter("Materials");
  const auto material_names = prm::split_string_list(s.text("names"));
  if (material_names.empty())
    throw InputError("Materials/names is empty: define at least one material");
  for (const auto& m : material_names)
  {
    s.enter(m);
    dem::Material mat;
    mat.name = m;
    mat.youngs_modulus = s.required_in_range("Young's modulus", 0, inf, true, true);
    mat.poisson_ratio = s.required_in_range("Poisson ratio", -1, 0.5, true, true);
    mat.density = s.required_in_range("density", 0, inf, true, true);
    mat.impact = read_impact_law(s);
    if (mat.impact.type != dem::ImpactLaw::Type::off && c.solver.normal_model != dem::NormalModel::hertz)
      throw InputError(s.path("impact law") + " = " + s.text("impact law") +
                       " needs Contact model/normal force = hertz");
    c.materials.push_back(mat);
    s.leave();
  }
  s.leave();

  // Which materials meet: particle materials with every particle and wall material.
  std::set<std::string> particle_mats, wall_mats;
  s.enter("Insertion");
  for (const auto& b : prm::split_string_list(s.text("names")))
  {
    s.enter(b);
    InsertionSpec ins;
    ins.name = b;
    ins.material = s.text("material");
    particle_mats.insert(ins.material);
    ins.shape = s.text("shape") == "tuber" ? InsertionSpec::Shape::tuber : InsertionSpec::Shape::sphere;
    if (ins.shape == InsertionSpec::Shape::tuber)
    {
      ins.tuber.mean_mass = s.positive("tuber mean mass");
      ins.tuber.mass_std = s.real("tuber mass std");
      ins.tuber.length = s.positive("tuber length");
      ins.tuber.tip_radius = s.positive("tuber tip radius");
      if (!(ins.tuber.length > 2 * ins.tuber.tip_radius))
        throw InputError(s.path("tuber length") + " = " + s.text("tuber length") +
                         " must exceed twice the tip radius (" + s.text("tuber tip radius") + ")");
      if (!(ins.tuber.mass_std < 0.5 * ins.tuber.mean_mass))
        throw InputError(s.path("tuber mass std") + " = " + s.text("tuber mass std") +
                         " must be below half the mean mass (masses are drawn within 2 std)");
      if (s.text("type") != "lattice")
        throw InputError(s.path("type") + ": tubers are inserted on a lattice");
    }
    if (s.text("type") == "lattice")
    {
      ins.type = InsertionSpec::Type::lattice;
      auto& L = ins.lattice;
      L.count = s.integer("count");
      if (L.count <= 0)
        throw InputError(s.path("count") + " = " + std::to_string(L.count) + " must be > 0");
      L.radius = s.positive("radius");
      L.radius_spread = s.real("radius spread");
      L.region = {s.vec("lower corner"), s.vec("upper corner")};
      for (int d = 0; d < 3; ++d)
        if (!(L.region.hi[d] > L.region.lo[d]))
          throw InputError(s.path("upper corner") + " must exceed " + s.path("lower corner") +
                           " in every direction: the insertion region is empty");
      L.velocity = s.vec("velocity");
      L.gap = s.real("gap");
      L.seed = static_cast<std::uint64_t>(s.integer("seed"));
    }
    else
    {
      ins.type = InsertionSpec::Type::data_file;
      ins.file = resolve(base, s.text("file"));
      if (!file_exists(ins.file))
        throw InputError(s.path("file") + " = '" + s.text("file") + "': file not found (looked for " +
                         ins.file + ")");
    }
    c.insertions.push_back(ins);
    s.leave();
  }
  s.leave();

  s.enter("Walls");
  for (const auto& w : prm::split_string_list(s.text("names")))
  {
    s.enter(w);
    WallSpec ws;
    ws.name = w;
    ws.material = s.text("material");
    wall_mats.insert(ws.material);
    const std::string type = s.text("type");
    if (type == "plane")
      ws.geometry = dem::PlaneGeometry{s.vec("point"), s.unit_vec("normal")};
    else if (type == "plate")
    {
      dem::PlateGeometry g;
      g.centre = s.vec("centre");
      g.normal = s.unit_vec("normal");
      const dem::Vec3 u = s.vec("u axis");
      const dem::Vec3 u_perp = u - dem::dot(u, g.normal) * g.normal;
      if (dem::norm(u_perp) < 1e-12)
        throw InputError(s.path("u axis") + " must not be parallel to " + s.path("normal"));
      g.u_axis = dem::normalized(u_perp);
      g.half_u = s.positive("half width u");
      g.half_v = s.positive("half width v");
      ws.geometry = g;
    }
    else if (type == "cylinder")
      ws.geometry = dem::CylinderGeometry{s.vec("centre"), s.unit_vec("axis"), s.positive("radius"),
                                          s.positive("half length")};
    else if (type == "box")
    {
      dem::BoxGeometry g{s.vec("lower corner"), s.vec("upper corner"), s.boolean("inside")};
      for (int d = 0; d < 3; ++d)
        if (!(g.hi[d] > g.lo[d]))
          throw InputError(s.path("upper corner") + " must exceed " + s.path("lower corner"));
      ws.geometry = g;
    }
    else
    {
      ws.mesh_file = resolve(base, s.text("file"));
      if (s.text("file").empty() || !file_exists(ws.mesh_file))
        throw InputError(s.path("file") + " = '" + s.text("file") + "': mesh file not found" +
                         (s.text("file").empty() ? "" : " (looked for " + ws.mesh_file + ")"));
      ws.mesh_scale = s.real("scale");
      if (!(ws.mesh_scale > 0))
        throw InputError(s.path("scale") + " must be > 0");
      ws.geometry = dem::MeshGeometry{};
    }

    s.enter("Motion");
    dem::Kinematics& k = ws.motion;
    const std::string mt = s.text("type");
    k.start_time = s.real("start time");
    k.surface_velocity = s.vec("surface velocity");
    using Seg = dem::MotionSegment;
    if (mt == "static")
      k.type = dem::Kinematics::Type::fixed;
    else if (mt == "translation")
    {
      k.type = dem::Kinematics::Type::sequence;
      Seg seg;
      seg.type = Seg::Type::translate;
      seg.duration = std::numeric_limits<double>::infinity();
      seg.velocity = s.vec("velocity");
      k.segments.push_back(seg);
    }
    else if (mt == "rotation")
    {
      k.type = dem::Kinematics::Type::sequence;
      Seg seg;
      seg.type = Seg::Type::rotate;
      seg.duration = std::numeric_limits<double>::infinity();
      seg.axis_point = s.vec("axis point");
      seg.axis = s.unit_vec("axis direction");
      seg.angular_speed = s.real("angular speed");
      k.segments.push_back(seg);
    }
    else if (mt == "sequence")
    {
      k.type = dem::Kinematics::Type::sequence;
      k.cyclic = s.boolean("cyclic");
      const auto segs = prm::split_string_list(s.text("segments"));
      if (segs.empty())
        throw InputError(s.path("segments") + " is empty: a sequence needs at least one segment");
      for (std::size_t q = 0; q < segs.size(); ++q)
      {
        s.enter(segs[q]);
        Seg seg;
        const std::string st = s.text("type");
        seg.type = st == "rest" ? Seg::Type::rest : st == "translate" ? Seg::Type::translate : Seg::Type::rotate;
        const std::string d = s.text("duration");
        seg.duration = d == "inf" ? std::numeric_limits<double>::infinity() : s.required_in_range("duration", 0, inf, true, true);
        if (k.cyclic && !std::isfinite(seg.duration))
          throw InputError(s.path("duration") + " = inf is not allowed in a cyclic sequence");
        seg.velocity = s.vec("velocity");
        seg.axis_point = s.vec("axis point");
        seg.axis = s.unit_vec("axis direction");
        seg.angular_speed = s.real("angular speed");
        k.segments.push_back(seg);
        s.leave();
      }
    }
    else
    {
      k.type = dem::Kinematics::Type::chain;
      k.chain.c1 = s.vec("sprocket centre 1");
      k.chain.c2 = s.vec("sprocket centre 2");
      k.chain.plane_normal = s.unit_vec("chain plane normal");
      k.chain.radius = s.positive("sprocket radius");
      k.chain.speed = s.real("chain speed");
      k.chain.phase = s.real("phase");
      if (dem::norm(k.chain.c2 - k.chain.c1) <= 0)
        throw InputError(s.path("sprocket centre 2") + " must differ from sprocket centre 1");
    }
    s.leave();
    c.walls.push_back(std::move(ws));
    s.leave();
  }
  s.leave();

  c.rig = read_rig(s);
  c.agglomerate = read_agglomerate(s);
  c.separator = read_separator(s);
  if (int(c.rig.enabled) + int(c.agglomerate.enabled) + int(c.separator.enabled) > 1)
    throw InputError("more than one of Paper1 rig/enable, Paper2 agglomerate/enable and Paper2 separator/enable "
                     "is true: one machine per case");
  if (c.insertions.empty() && !c.rig.enabled && !c.agglomerate.enabled && !c.separator.enabled)
    throw InputError("Insertion/names is empty: the case has no particles (and none of Paper1 rig/enable, "
                     "Paper2 agglomerate/enable, Paper2 separator/enable is true)");
  // The materials a machine section names must be declared; they join the particle / wall sets.
  using NamedMaterial = std::pair<const char*, const std::string*>;
  auto check_materials = [&](const std::string& section, std::initializer_list<NamedMaterial> used)
  {
    std::string all;
    for (const auto& m : material_names)
      all += (all.empty() ? "" : ", ") + m;
    for (const auto& [key, name] : used)
      if (std::find(material_names.begin(), material_names.end(), *name) == material_names.end())
        throw InputError(section + "/" + key + " = '" + *name + "' is not one of Materials/names (" + all + ")");
  };
  auto set_closed_domain = [&](const dem::Box& box)
  {
    c.domain.lower = box.lo;
    c.domain.upper = box.hi;
    c.domain.periodic = {false, false, false};
  };
  if (c.agglomerate.enabled)
  {
    const Paper2AgglomerateSpec& a = c.agglomerate;
    check_materials("Paper2 agglomerate", {{"soil material", &a.soil_material},
                                           {"potato material", &a.potato_material},
                                           {"trough material", &a.trough_material},
                                           {"plane material", &a.plane_material}});
    particle_mats.insert({a.soil_material, a.potato_material});
    wall_mats.insert({a.trough_material, a.plane_material});
    set_closed_domain(agglomerate_domain(a));
  }
  if (c.separator.enabled)
  {
    Paper2SeparatorSpec& sep = c.separator;
    const std::string given = sep.agglomerate_file;
    sep.agglomerate_file = resolve(base, given);
    if (!file_exists(sep.agglomerate_file))
      throw InputError("Paper2 separator/agglomerate file = '" + given + "': file not found (looked for " +
                       sep.agglomerate_file + ")");
    check_materials("Paper2 separator", {{"soil material", &sep.soil_material},
                                         {"potato material", &sep.potato_material},
                                         {"chain material", &sep.chain_material},
                                         {"blade material", &sep.blade_material},
                                         {"frame material", &sep.frame_material}});
    particle_mats.insert({sep.soil_material, sep.potato_material});
    wall_mats.insert({sep.chain_material, sep.blade_material, sep.frame_material});
    const SeparatorLayout g = separator_layout(sep);
    set_closed_domain(g.domain);
    c.solver.gravity = g.gravity; // the tilt is applied by turning gravity (Sec. 2.2.4)
  }
  if (c.rig.enabled)
  {
    check_materials("Paper1 rig", {{"tuber material", &c.rig.tuber_material},
                                   {"belt material", &c.rig.belt_material},
                                   {"plate material", &c.rig.plate_material},
                                   {"box material", &c.rig.box_material}});
    particle_mats.insert(c.rig.tuber_material);
    wall_mats.insert({c.rig.belt_material, c.rig.plate_material, c.rig.box_material});
    set_closed_domain(rig_layout(c.rig).domain);
  }

  // Interaction properties of every pair of materials that can meet.
  const int n = static_cast<int>(c.materials.size());
  c.interactions.assign(static_cast<std::size_t>(n * n), {});
  c.pairs_meet.assign(static_cast<std::size_t>(n * n), 0);
  s.enter("Interactions");
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j)
    {
      const std::string& a = material_names[i];
      const std::string& b = material_names[j];
      const bool meet = (particle_mats.count(a) && (particle_mats.count(b) || wall_mats.count(b))) ||
                        (particle_mats.count(b) && wall_mats.count(a));
      s.enter(a + "-" + b);
      dem::InteractionProperties ip;
      c.pairs_meet[i * n + j] = c.pairs_meet[j * n + i] = meet;
      if (meet)
      {
        ip.restitution = s.required_in_range("restitution", 0, 1, true, false);
        ip.friction = s.required_in_range("friction", 0, inf, false, true);
        ip.rolling_friction = s.required_in_range("rolling friction", 0, inf, false, true);
      }
      c.interactions[i * n + j] = c.interactions[j * n + i] = ip;
      s.leave();
    }
  s.leave();

  c.bonds = read_bonds(s, material_names, c.solver.bonds);

  s.enter("Output");
  c.output.snapshot_interval = s.real("snapshot interval");
  c.output.time_series_interval = s.real("time series interval");
  c.output.checkpoint_interval = s.real("checkpoint interval");
  c.output.final_checkpoint = s.boolean("final checkpoint");
  c.output.progress_interval = s.real("progress interval");
  s.leave();
  return c;
}

void print_parameters(const std::string& prm_file, std::ostream& out)
{
  ParameterHandler prm;
  if (!prm_file.empty())
    parse(prm, prm_file, {});
  else
    declare_all(prm, Names{});
  prm.print_parameters(out, ParameterHandler::PRM);
}

dem::ParticleStore make_particles(const CaseSetup& c)
{
  dem::ParticleStore all;
  dem::GlobalId next_id = 1;
  for (const auto& ins : c.insertions)
  {
    if (ins.shape == InsertionSpec::Shape::tuber)
      continue;
    int mat = -1;
    for (std::size_t m = 0; m < c.materials.size(); ++m)
      if (c.materials[m].name == ins.material)
        mat = static_cast<int>(m);
    dem::ParticleStore batch;
    try
    {
      if (ins.type == InsertionSpec::Type::lattice)
      {
        dem::LatticeInsertion L = ins.lattice;
        L.material = mat;
        L.density = c.materials[mat].density;
        batch = dem::make_lattice(L, next_id);
      }
      else
        batch = dem::read_lammps_data(ins.file, mat, next_id - 1);
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError("Insertion/" + ins.name + ": " + e.what());
    }
    for (std::size_t k = 0; k < batch.size(); ++k)
      next_id = std::max(next_id, batch.gid[k] + 1);
    if (all.size() == 0)
      all = std::move(batch); // no copy of a large bed
    else
      for (std::size_t k = 0; k < batch.size(); ++k)
        all.push_back_from(batch, k);
  }
  all.n_owned = all.size();
  // Ids must be unique (data files may collide with earlier batches).
  std::vector<dem::GlobalId> ids(all.gid);
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
    throw InputError("Insertion: two batches produce the same particle id; put data-file batches first");
  return all;
}

std::pair<dem::BodyStore, dem::ParticleStore> make_clumps(const CaseSetup& c, const dem::ParticleStore& spheres)
{
  dem::BodyStore bodies;
  dem::ParticleStore members;
  dem::GlobalId next_sphere = 1, next_clump = 1;
  for (std::size_t i = 0; i < spheres.size(); ++i)
    next_sphere = std::max(next_sphere, spheres.gid[i] + 1);
  for (std::size_t b = 0; b < c.insertions.size(); ++b)
  {
    const InsertionSpec& ins = c.insertions[b];
    if (ins.shape != InsertionSpec::Shape::tuber)
      continue;
    int mat = 0;
    for (std::size_t m = 0; m < c.materials.size(); ++m)
      if (c.materials[m].name == ins.material)
        mat = static_cast<int>(m);
    dem::TuberModel model = ins.tuber;
    model.density = c.materials[mat].density;
    dem::ClumpShape mean;
    try
    {
      mean = dem::mean_tuber(model);
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError("Insertion/" + ins.name + ": " + e.what());
    }
    const auto masses = dem::tuber_masses(static_cast<int>(ins.lattice.count), model.mean_mass, model.mass_std,
                                          ins.lattice.seed);
    // Centres on a lattice with room for the largest tuber in any orientation.
    const double s_max = std::cbrt((model.mean_mass + 2.2 * model.mass_std) / mean.mass);
    const double reach = s_max * 0.5 * model.length;
    dem::LatticeInsertion L = ins.lattice;
    L.radius = reach;
    L.radius_spread = 0;
    L.density = model.density;
    L.material = mat;
    dem::ParticleStore sites;
    try
    {
      sites = dem::make_lattice(L, 0);
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError("Insertion/" + ins.name + ": " + e.what());
    }
    std::mt19937_64 rng(ins.lattice.seed + 7919);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (std::size_t k = 0; k < sites.size(); ++k)
    {
      const dem::ClumpShape t = dem::scale_to_mass(mean, masses[k]);
      dem::Quaternion q{n01(rng), n01(rng), n01(rng), n01(rng)}; // uniform random orientation
      q.normalize();
      const dem::GlobalId id = next_clump++;
      bodies.push_back(id, t.mass, t.inertia, sites.x[k], ins.lattice.velocity, q, {});
      for (std::size_t m = 0; m < t.offsets.size(); ++m)
      {
        members.push_back_sphere(next_sphere++, mat, t.radii[m], t.mass, sites.x[k] + q.rotate(t.offsets[m]),
                                 ins.lattice.velocity, {});
        members.clump.back() = id;
        members.body_offset.back() = t.offsets[m];
      }
    }
  }
  if (c.rig.enabled)
  {
    const int mat = material_index(c, c.rig.tuber_material);
    auto [rb, rm] = rig_tubers(c.rig, mat, c.materials[mat].density, next_clump, next_sphere);
    for (std::size_t k = 0; k < rb.size(); ++k)
      bodies.append(rb, k);
    for (std::size_t i = 0; i < rm.size(); ++i)
      members.push_back_from(rm, i);
  }
  members.n_owned = members.size();
  return {bodies, members};
}

double choose_time_step(const CaseSetup& c, const dem::ParticleStore& p)
{
  if (c.solver.time_step > 0)
    return c.solver.time_step;
  double t_min = std::numeric_limits<double>::infinity(); // an empty store does not constrain dt
  for (std::size_t i = 0; i < p.size(); ++i)
    t_min = std::min(t_min, dem::rayleigh_time(p.radius[i], c.materials[p.material[i]]));
  // Bonds are stiffer than the soft contacts of soil: their stability estimate, with the same
  // safety fraction (2 / omega_max -> fraction of it).
  if (c.bonds.enabled)
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t k = 0; k < c.solver.bonds.classes.size(); ++k)
        for (int mj = 0; mj < c.solver.bonds.n_materials; ++mj)
          if (c.solver.bonds.pair_class(p.material[i], mj) == static_cast<int>(k))
          {
            t_min = std::min(t_min, dem::bond_stable_time_step(c.solver.bonds.classes[k], p.radius[i], p.mass[i]));
            break;
          }
  return c.rayleigh_fraction * t_min;
}

dem::MaterialTable make_material_table(const CaseSetup& c)
{
  return dem::MaterialTable(c.materials, c.interactions, c.restitution_mapping,
                           c.solver.contact.limit_normal_force);
}

std::vector<dem::Wall> make_walls(const CaseSetup& c)
{
  std::vector<dem::Wall> walls;
  for (const auto& w : c.walls)
  {
    int mat = 0;
    for (std::size_t m = 0; m < c.materials.size(); ++m)
      if (c.materials[m].name == w.material)
        mat = static_cast<int>(m);
    dem::WallGeometry g = w.geometry;
    if (std::holds_alternative<dem::MeshGeometry>(g))
    {
      try
      {
        g = dem::read_stl(w.mesh_file, w.mesh_scale);
      }
      catch (const std::invalid_argument& e)
      {
        throw InputError("Walls/" + w.name + "/file: " + e.what());
      }
    }
    walls.emplace_back(w.name, std::move(g), mat, w.motion);
  }
  if (c.rig.enabled)
  {
    RigWalls rw = rig_walls(c.rig, material_index(c, c.rig.belt_material), material_index(c, c.rig.plate_material),
                            material_index(c, c.rig.box_material));
    for (auto& w : rw.walls)
      walls.push_back(std::move(w));
  }
  if (c.separator.enabled)
  {
    const Paper2SeparatorSpec& sep = c.separator;
    SeparatorWalls sw = separator_walls(sep, material_index(c, sep.chain_material),
                                        material_index(c, sep.blade_material), material_index(c, sep.frame_material));
    for (auto& w : sw.walls)
      walls.push_back(std::move(w));
  }
  return walls;
}

int rig_plate_wall(const CaseSetup& c)
{
  if (!c.rig.enabled)
    return -1;
  return static_cast<int>(c.walls.size()) + RigWalls::plate_wall; // the rig's walls follow the case's own
}

int material_index(const CaseSetup& c, const std::string& name)
{
  for (std::size_t m = 0; m < c.materials.size(); ++m)
    if (c.materials[m].name == name)
      return static_cast<int>(m);
  throw InputError("no material named '" + name + "'");
}
} // namespace tuberflow::apps
