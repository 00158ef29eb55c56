#pragma once
// A DEM case as read from a .prm file: one struct per section, each declared and parsed beside
// its struct (simulation_spec.h, domain_spec.h, solver_spec.h, material_spec.h, insertion_spec.h,
// wall_spec.h, interaction_spec.h, bond_spec.h, output_spec.h), plus the case components that
// are enabled (case_component.h): the machine, if any, and the others. read_case() is the list of
// those reads. Named entities (materials, walls, motion segments, insertion batches) are declared
// from the `names` lists, so the file reads
//   subsection Materials / set names = glass, steel / subsection glass ... end
// and every key of every entity is validated and documented (`tuberflow run --print-parameters`).
#include "case/bond_spec.h"
#include "case/insertion_spec.h"
#include "case/machine.h"
#include "case/material_spec.h"
#include "case/output_spec.h"
#include "case/simulation_spec.h"
#include "case/wall_spec.h"

#include "dem/domain.h"
#include "dem/material.h"
#include "dem/solver.h"
#include "dem/walls.h"

#include <memory>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace tuberflow::apps
{
struct CaseSetup
{
  std::string file; ///< the case file as given
  std::string name; ///< case file stem
  std::string dir;  ///< directory of the case file (relative file names are taken from here)
  SimulationSpec simulation;
  dem::SolverParameters
      solver; ///< assembled from Simulation, Neighbour search, Parallel, Contact model, Bonds
  dem::DomainParameters domain;
  bool domain_set = false; ///< Domain's corners given, or set by a machine (set_closed_domain)
  dem::RestitutionMapping restitution_mapping = dem::RestitutionMapping::exact;
  std::vector<dem::Material> materials;
  std::vector<dem::InteractionProperties> interactions; ///< n x n, symmetric
  std::vector<char> pairs_meet; ///< n x n: 1 where the two materials can touch (particle involved)
  std::vector<WallSpec> walls;
  std::vector<InsertionSpec> insertions;
  BondSpec bonds; ///< with bonds.enabled, solver.bonds holds the classes
  OutputSpec output;
  /// The machine: the enabled one of the registered machines, or GenericCase (never null).
  std::shared_ptr<Machine> machine;
  /// The other enabled components, in registration order.
  std::vector<std::shared_ptr<CaseComponent>> components;
  /// Materials of particles and of walls (which pairs meet, for Interactions).
  std::set<std::string> particle_materials, wall_materials;

  /// Index of a material by name (InputError if there is none).
  int material_index(const std::string& name) const;
  /// For components' configure(): `key` (a path such as "Paper1 rig/tuber material") names a
  /// particle / wall material; InputError "key = 'name' is not one of Materials/names (...)".
  void use_particle_material(const std::string& key, const std::string& name);
  void use_wall_material(const std::string& key, const std::string& name);
  /// A closed simulation box (machines that set the domain themselves).
  void set_closed_domain(const dem::Box& box);
  /// A file name of the case, relative to its directory unless absolute.
  std::string resolve(const std::string& file) const;
};

/// Reads and validates a case. `overrides` are "section/subsection/key=value" strings applied
/// after the file. Throws tuberflow::InputError with a message that names the key, the value and
/// the allowed range (or the file and line).
CaseSetup read_case(const std::string& prm_file, const std::vector<std::string>& overrides);

/// The value of one key of a case ("Section/Sub/key") as the case reads it: from the file, the
/// included files and the overrides, or the declared default. Throws InputError naming the key
/// when the case declares no such key (the message lists the keys of its nearest section).
std::string case_key_value(const std::string& prm_file, const std::vector<std::string>& overrides,
                           const std::string& key);

/// The options of a selection key of a case ("Paper1 rig/tuber shape": clump, sphere), in
/// declared order; empty when the key is numeric or another kind. Throws InputError naming the
/// key when the case declares no such key.
std::vector<std::string> case_key_options(const std::string& prm_file, const std::string& key);

/// Writes every declared key with its documentation (for `tuberflow run --print-parameters`).
void print_parameters(const std::string& prm_file, std::ostream& out);

/// Time step: the given one, or rayleigh_fraction x the smallest Rayleigh time of the particles
/// (infinity for an empty store); with bonds also at most rayleigh_fraction x the bonds' stability
/// estimate (dem::bond_stable_time_step) for the particles of bonded materials.
double choose_time_step(const CaseSetup& c, const dem::ParticleStore& particles);

/// Material table and the case's own walls (meshes read here; InputError naming the wall).
dem::MaterialTable make_material_table(const CaseSetup& c);
std::vector<dem::Wall> make_walls(const CaseSetup& c);
} // namespace tuberflow::apps
