#include "case/wall_spec.h"

#include "case/motion_spec.h"

#include <fstream>

namespace tuberflow::apps
{
namespace
{
void declare_wall(prm::ParameterHandler& prm, const CaseNames& names, const std::string& w)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection(w);
  prm.declare_entry("type", "", RequiredSelection("plane|plate|cylinder|box|mesh"),
                    "plane: half-space (point, normal); plate: finite two-sided rectangle "
                    "(centre, normal, u axis, half widths); cylinder: solid finite cylinder "
                    "(centre, axis, radius, half length); box: lower/upper corner, inside; "
                    "mesh: STL file (ASCII or binary), scale. Required, and so is every geometry key of "
                    "the type.");
  prm.declare_entry("material", "", RequiredSelection(selection(names.materials)),
                    "Wall material, one of Materials/names (required).");
  declare_required_vec(prm, "point", "plane: a point on the plane [m]");
  declare_required_vec(prm, "normal", "plane/plate: normal (towards the particles for a plane)");
  declare_required_vec(prm, "centre", "plate/cylinder: centre [m]");
  declare_required_vec(prm, "u axis", "plate: in-plane axis u (made orthogonal to the normal)");
  prm.declare_entry("half width u", "", Required(Patterns::Double(0)),
                    "plate: half width along u [m] (required)");
  prm.declare_entry("half width v", "", Required(Patterns::Double(0)),
                    "plate: half width along normal x u [m] (required)");
  declare_required_vec(prm, "axis", "cylinder: axis direction");
  prm.declare_entry("radius", "", Required(Patterns::Double(0)),
                    "cylinder: radius [m] (required)");
  prm.declare_entry("half length", "", Required(Patterns::Double(0)),
                    "cylinder: half length [m] (required)");
  declare_required_vec(prm, "lower corner", "box: lower corner [m]");
  declare_required_vec(prm, "upper corner", "box: upper corner [m]");
  prm.declare_entry("inside", "", Required(Patterns::Bool()),
                    "box: true = particles inside (a container), false = outside (required)");
  prm.declare_entry("file", "", Patterns::Anything(), "mesh: STL file (relative to the .prm)");
  prm.declare_entry("scale", "1", Patterns::Double(0), "mesh: factor from file units to m");
  const auto it = names.segments.find(w);
  MotionSpec::declare_parameters(prm, it == names.segments.end() ? std::vector<std::string>{}
                                                                 : it->second);
  prm.leave_subsection();
}

dem::PlateGeometry parse_plate(Section& s)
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
  return g;
}

/// The geometry of the current wall subsection (a mesh: its file, read later by make()).
void parse_geometry(Section& s, const std::string& case_dir, WallSpec& ws)
{
  const std::string type = s.required_text("type", "plane|plate|cylinder|box|mesh");
  if (type == "plane")
    ws.geometry = dem::PlaneGeometry{s.vec("point"), s.unit_vec("normal")};
  else if (type == "plate")
    ws.geometry = parse_plate(s);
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
    const std::string file = s.text("file");
    ws.mesh_file = file.empty() || file[0] == '/' ? file : case_dir + "/" + file;
    if (file.empty() || !std::ifstream(ws.mesh_file).good())
      throw InputError(s.path("file") + " = '" + file + "': mesh file not found" +
                       (file.empty() ? "" : " (looked for " + ws.mesh_file + ")"));
    ws.mesh_scale = s.real("scale");
    if (!(ws.mesh_scale > 0))
      throw InputError(s.path("scale") + " must be > 0");
    ws.geometry = dem::MeshGeometry{};
  }
}
} // namespace

void WallSpec::declare_parameters(prm::ParameterHandler& prm, const CaseNames& names)
{
  prm.enter_subsection("Walls");
  prm.declare_entry("names", "", prm::Patterns::List(prm::Patterns::Anything()),
                    "Names of the walls.");
  for (const auto& w : names.walls)
    declare_wall(prm, names, w);
  prm.leave_subsection();
}

std::vector<WallSpec> WallSpec::parse_parameters(Section& s, const std::string& case_dir)
{
  std::vector<WallSpec> walls;
  s.enter("Walls");
  for (const auto& w : prm::split_string_list(s.text("names")))
  {
    s.enter(w);
    WallSpec ws;
    ws.name = w;
    ws.material = s.required_text("material", "Materials/names");
    parse_geometry(s, case_dir, ws);
    ws.motion = MotionSpec::parse_parameters(s);
    walls.push_back(std::move(ws));
    s.leave();
  }
  s.leave();
  return walls;
}

dem::Wall WallSpec::make(int material_index) const
{
  dem::WallGeometry g = geometry;
  if (std::holds_alternative<dem::MeshGeometry>(g))
  {
    try
    {
      g = dem::read_stl(mesh_file, mesh_scale);
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError("Walls/" + name + "/file: " + e.what());
    }
  }
  return dem::Wall(name, std::move(g), material_index, motion);
}
} // namespace tuberflow::apps
