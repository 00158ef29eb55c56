#pragma once
// Creating particles: a jittered lattice filling a region (deterministic from a seed), or a
// LIGGGHTS/LAMMPS `read_data` text file (Atoms: id type diameter density x y z; Velocities: id vx
// vy vz wx wy wz), so that this code and LIGGGHTS can start from the very same bed.
#include "dem/domain.h"
#include "dem/particles.h"

#include <cstdint>
#include <string>

namespace tuberflow::dem
{
struct LatticeInsertion
{
  Box region;                 ///< particles' centres stay inside [m]
  std::int64_t count = 0;     ///< number of spheres
  double radius = 0;          ///< mean radius [m]
  double radius_spread = 0;   ///< radii uniform in radius * [1 - spread, 1 + spread] [-]
  double density = 0;         ///< [kg/m^3]
  int material = 0;
  Vec3 velocity;              ///< initial velocity [m/s]
  double gap = 0.2;           ///< lattice gap between neighbours, relative to the max radius [-]
  std::uint64_t seed = 1;     ///< random jitter and radii
};

/// Sites on a simple cubic lattice of spacing 2 r_max (1 + gap/2), filled from the bottom (lowest
/// z) layer up, each jittered by up to gap r_max / 4 per axis: no two spheres overlap. Global ids
/// first_id, first_id + 1, ... Throws std::invalid_argument when the region cannot hold `count`.
ParticleStore make_lattice(const LatticeInsertion& ins, GlobalId first_id);

/// Reads a LAMMPS/LIGGGHTS data file; ids are kept (shifted by id_offset). Mass from the file's
/// density and diameter.
ParticleStore read_lammps_data(const std::string& filename, int material, GlobalId id_offset);
} // namespace tuberflow::dem
