// `tuberflow fem-surface PART.prm --boundary-ids IDS --output FILE.stl`: the surface of an FEM part
// that a coupled case's mesh wall must be (Coupling/mesh wall, apps/coupling/): the faces with the
// given boundary ids, triangulated exactly as the coupling does (coupling/surface_wall.h: p x p
// sub-quads per face of degree p, two triangles each), written as an ASCII STL with 17 significant
// digits (dem::read_stl keeps them, so the wall matches the surface to round-off). The FEM part is
// loaded from the FEM plugin, as a coupled run loads it.
#include "commands/commands.h"

#include "coupling/coupling_parameters.h"
#include "coupling/fem_plugin_loader.h"
#include "coupling/surface_wall.h"

#include "dem/output.h"

#include <cstdio>
#include <fstream>
#include <iostream>

namespace tuberflow::apps
{
namespace
{
const char* const usage =
    "usage: tuberflow fem-surface PART.prm --boundary-ids IDS --output FILE.stl\n"
    "Writes the surface of the FEM part PART.prm (inputs/fem/*.prm style) on the boundary ids IDS\n"
    "(comma-separated, in [0, 255]) as the triangle mesh a coupled case's `Coupling/mesh wall`\n"
    "must be (ASCII STL, metres, outward normals). Exit codes: 0, 1 failure, 2 bad input.\n";

std::set<int> parse_ids(const std::string& text)
{
  std::set<int> ids = coupling::parse_boundary_ids(text, "fem-surface: --boundary-ids");
  if (ids.empty())
    throw InputError("fem-surface: --boundary-ids is empty (expected integers in [0, 255])");
  return ids;
}

void write_ascii_stl(const dem::MeshGeometry& m, const std::string& file)
{
  std::ofstream out(file + ".part");
  if (!out)
    throw InputError("fem-surface: --output " + file + ": cannot write");
  out << "solid fem_surface\n";
  char line[160];
  for (const auto& t : m.triangles)
  {
    const dem::Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    dem::Vec3 n = cross(b - a, c - a);
    const double len = norm(n);
    if (len > 0)
      n = (1.0 / len) * n;
    std::snprintf(line, sizeof line, "facet normal %.17g %.17g %.17g\n", n.x, n.y, n.z);
    out << line << " outer loop\n";
    for (const dem::Vec3* v : {&a, &b, &c})
    {
      std::snprintf(line, sizeof line, "  vertex %.17g %.17g %.17g\n", v->x, v->y, v->z);
      out << line;
    }
    out << " endloop\nendfacet\n";
  }
  out << "endsolid fem_surface\n";
  out.close();
  dem::commit_file(file);
}
} // namespace

int fem_surface_command(const Args& args, MPI_Comm comm)
{
  coupling::FemPartOptions o;
  std::string output;
  bool have_ids = false;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--help")
      throw HelpRequested(usage);
    else if (a == "--boundary-ids" && has_value)
      o.coupled_boundary_ids = parse_ids(args[++i]), have_ids = true;
    else if (a == "--output" && has_value)
      output = args[++i];
    else if (a.rfind("--", 0) == 0)
      throw InputError("fem-surface: unknown option or missing value: " + a + "\n" + usage);
    else if (o.part_file.empty())
      o.part_file = a;
    else
      throw InputError("fem-surface: more than one part file given: " + a);
  }
  if (o.part_file.empty() || !have_ids || output.empty())
    throw InputError(std::string("fem-surface: PART.prm, --boundary-ids and --output are required\n") +
                     usage);
  if (!std::ifstream(o.part_file).good())
    throw InputError("fem-surface: part file " + o.part_file + " not found");
  const auto part = coupling::load_fem_part(o, comm);
  const coupling::SurfaceTriangles t = coupling::triangulate(part->surface());
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0)
  {
    write_ascii_stl(t.mesh, output);
    std::cout << "fem-surface: " << t.mesh.triangles.size() << " triangles, "
              << t.mesh.vertices.size() << " vertices -> " << output << std::endl;
  }
  return 0;
}
} // namespace tuberflow::apps
