// A test-only FEM plugin: the C entry point of coupling/fem_part.h creating a SpringPlatePart
// from a small "key value" part file (degree, nx, ny, mass, stiffness, damping, rigid), so that
// the plugin loader is tested without deal.II.
#include "spring_plate_part.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

extern "C" tuberflow::coupling::FemPart*
tuberflow_create_fem_part(const tuberflow::coupling::FemPartOptions* options, MPI_Comm)
{
  using namespace tuberflow::coupling::test;
  std::ifstream in(options->part_file);
  if (!in)
    throw std::invalid_argument("part file = '" + options->part_file + "': file not found");
  SpringPlateOptions o;
  o.time_step = options->time_step;
  std::string key;
  while (in >> key)
  {
    if (key[0] == '#')
    {
      std::string rest;
      std::getline(in, rest);
      continue;
    }
    double v = 0;
    in >> v;
    if (key == "degree")
      o.degree = static_cast<int>(v);
    else if (key == "nx")
      o.nx = static_cast<int>(v);
    else if (key == "ny")
      o.ny = static_cast<int>(v);
    else if (key == "mass")
      o.mass = v;
    else if (key == "stiffness")
      o.stiffness = v;
    else if (key == "damping")
      o.damping = v;
    else if (key == "rigid")
      o.rigid = v != 0;
    else
      throw std::invalid_argument("part file: unknown key " + key);
  }
  return new SpringPlatePart(o);
}
