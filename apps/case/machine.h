#pragma once
// A machine: the case component that generates a whole case (geometry, particles, sensors, its
// own outputs and summary) from a few parameters, e.g. the Paper 1 rig or the Paper 2 separator.
// A case enables at most one machine (its section's `enable` key); a case without one is a plain
// DEM case (GenericCase, generic_case.h), which is also what most machines build on. Besides the
// hooks of every component (case_component.h) a machine decides the run's shape: its initial
// state, whether Simulation/end time ends it, its final state file and the lines that open the run.
#include "case/case_component.h"

#include "dem/bodies.h"
#include "dem/output.h"
#include "dem/particles.h"

#include <string>

namespace tuberflow::apps
{
/// What the run starts from (the same on every rank).
struct InitialState
{
  dem::ParticleStore spheres; ///< free spheres
  dem::BodyStore clumps;      ///< rigid clumps ...
  dem::ParticleStore members; ///< ... and their member spheres (ids after the free spheres')
  /// Instead of particles: a checkpoint imported as the initial state (dem::read_checkpoint with
  /// `import`); `import_key` names it in messages ("Paper2 separator/agglomerate file").
  std::string import_file, import_key;
  dem::ImportOptions import;
};

/// The file that holds the final state.
struct StateFile
{
  std::string name = "checkpoint.h5";
  bool always = false; ///< written whatever Output/final checkpoint says
};

class Machine : public CaseComponent
{
public:
  /// The initial state; the default is the case's Insertion batches (insertion_spec.h).
  /// Called once, before the solver exists (a machine may record what it made).
  virtual InitialState initial_state(const CaseSetup& c);
  /// Whether the run ends at Simulation/end time; otherwise the machine stops it itself
  /// (CaseRun::request_stop, e.g. after its last stage).
  virtual bool stops_at_end_time() const { return true; }
  virtual StateFile state_file() const { return {}; }
  /// Rank 0 (unless quiet), before the first step: the lines that open the run.
  virtual void announce(const CaseRun& run) const = 0;
};
} // namespace tuberflow::apps
