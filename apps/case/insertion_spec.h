#pragma once
// Section `Insertion`: the batches of particles inserted at t = 0, spheres or Paper 1 tuber
// clumps, on a jittered lattice in a box region or from a LAMMPS/LIGGGHTS data file.
#include "case/case_names.h"
#include "case/section.h"

#include "dem/bodies.h"
#include "dem/insertion.h"
#include "dem/material.h"
#include "dem/particles.h"
#include "dem/tuber.h"

#include <string>
#include <utility>
#include <vector>

namespace tuberflow::apps
{
struct InsertionSpec
{
  std::string name;
  enum class Type
  {
    lattice,
    data_file
  } type = Type::lattice;
  std::string material;
  enum class Shape
  {
    sphere,
    tuber ///< Paper 1 six-sphere tuber clumps, scaled per tuber by mass (Eq. 1)
  } shape = Shape::sphere;
  dem::TuberModel tuber;         ///< tuber: model (length, tip radius, mean mass, spread; density
                                 ///< from the material)
  dem::LatticeInsertion lattice; ///< lattice: region, count, radius, ...
  std::string file;              ///< data file

  static void declare_parameters(prm::ParameterHandler& prm, const CaseNames& names);
  /// The batches of Insertion/names; data files are resolved against `case_dir` and must exist.
  static std::vector<InsertionSpec> parse_parameters(Section& s, const std::string& case_dir);
};

/// The spheres of every sphere batch (same list on every rank), ids from 1. Throws InputError
/// naming the batch (e.g. an insertion region that cannot hold the requested count).
dem::ParticleStore make_particles(const std::vector<InsertionSpec>& insertions,
                                  const std::vector<dem::Material>& materials);

/// The rigid clumps of every tuber batch (same on every rank): clumps (ids from 1) and their
/// member spheres, with ids after those of `spheres`.
std::pair<dem::BodyStore, dem::ParticleStore>
make_clumps(const std::vector<InsertionSpec>& insertions,
            const std::vector<dem::Material>& materials, const dem::ParticleStore& spheres);
} // namespace tuberflow::apps
