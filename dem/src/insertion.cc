#include "dem/insertion.h"

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

namespace tuberflow::dem
{
ParticleStore make_lattice(const LatticeInsertion& ins, GlobalId first_id)
{
  const double r_max = ins.radius * (1.0 + ins.radius_spread);
  const double spacing = 2.0 * r_max * (1.0 + 0.5 * ins.gap);
  const double jitter = 0.25 * ins.gap * r_max;
  long n[3];
  for (int d = 0; d < 3; ++d)
  {
    const double room = ins.region.hi[d] - ins.region.lo[d] - 2.0 * r_max;
    n[d] = room < 0 ? 0 : static_cast<long>(std::floor(room / spacing)) + 1;
  }
  const long capacity = n[0] * n[1] * n[2];
  if (capacity < ins.count)
    throw std::invalid_argument("the insertion region holds only " + std::to_string(capacity) +
                                " spheres of radius " + std::to_string(r_max) + " m on a lattice of spacing " +
                                std::to_string(spacing) + " m, but " + std::to_string(ins.count) +
                                " were requested: enlarge the region or reduce the count");
  std::mt19937_64 rng(ins.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleStore p;
  p.reserve(static_cast<std::size_t>(ins.count));
  constexpr double pi = 3.14159265358979323846;
  for (long k = 0; k < ins.count; ++k)
  {
    const long i = k % n[0], j = (k / n[0]) % n[1], l = k / (n[0] * n[1]);
    Vec3 x{ins.region.lo.x + r_max + i * spacing, ins.region.lo.y + r_max + j * spacing,
           ins.region.lo.z + r_max + l * spacing};
    x += Vec3{jitter * u(rng), jitter * u(rng), jitter * u(rng)};
    const double r = ins.radius * (1.0 + ins.radius_spread * u(rng));
    const double m = 4.0 / 3.0 * pi * r * r * r * ins.density;
    p.push_back_sphere(first_id + k, ins.material, r, m, x, ins.velocity, {});
  }
  p.n_owned = p.size();
  return p;
}

ParticleStore read_lammps_data(const std::string& filename, int material, GlobalId id_offset)
{
  std::ifstream in(filename);
  if (!in)
    throw std::invalid_argument("cannot open particle data file '" + filename + "'");
  std::string line;
  std::string section;
  std::map<long long, std::size_t> index;
  ParticleStore p;
  constexpr double pi = 3.14159265358979323846;
  long line_no = 0;
  while (std::getline(in, line))
  {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos)
      line.resize(hash);
    std::istringstream s(line);
    std::string first;
    if (!(s >> first))
      continue;
    if (first == "Atoms" || first == "Velocities")
    {
      section = first;
      continue;
    }
    if (!std::isdigit(static_cast<unsigned char>(first[0])) && first[0] != '-')
    {
      section.clear();
      continue;
    }
    if (section == "Atoms")
    {
      long long id = std::stoll(first);
      int type;
      double diameter, density;
      Vec3 x;
      if (!(s >> type >> diameter >> density >> x.x >> x.y >> x.z))
        throw std::invalid_argument(filename + ":" + std::to_string(line_no) +
                                    ": expected 'id type diameter density x y z'");
      const double r = 0.5 * diameter;
      index[id] = p.size();
      p.push_back_sphere(id + id_offset, material, r, 4.0 / 3.0 * pi * r * r * r * density, x, {}, {});
    }
    else if (section == "Velocities")
    {
      long long id = std::stoll(first);
      Vec3 v, w;
      if (!(s >> v.x >> v.y >> v.z >> w.x >> w.y >> w.z))
        throw std::invalid_argument(filename + ":" + std::to_string(line_no) +
                                    ": expected 'id vx vy vz wx wy wz'");
      const auto it = index.find(id);
      if (it == index.end())
        throw std::invalid_argument(filename + ":" + std::to_string(line_no) + ": velocity for unknown atom " +
                                    std::to_string(id));
      p.v[it->second] = v;
      p.w[it->second] = w;
    }
  }
  if (p.size() == 0)
    throw std::invalid_argument("particle data file '" + filename + "' holds no Atoms");
  p.n_owned = p.size();
  return p;
}
} // namespace tuberflow::dem
