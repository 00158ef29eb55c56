#pragma once
// A case component: one section of a DEM case file together with what it brings to the run.
// It declares and parses its section beside its own struct, and contributes materials, domain,
// walls, particles, observers of the DEM step (sensors, servos, externally driven walls, outputs,
// stop conditions) and keys of summary.json. Machines (apps/machines/, machine.h) are components
// that generate a whole case; the DEM-FEM coupling will be one that is not a machine. Components
// are listed once, in apps/case/components.cc (their order is their order everywhere below).
//
// The case runner (case_run.h) calls, in this order:
//   read_case():  declare_parameters        every registered component (`--print-parameters`)
//                 parse_parameters          every component; enabled() decides whether it stays
//                 configure                 enabled ones, before Interactions are read: the
//                                           materials they use, the domain, gravity
//                 check                     the whole case is read (cross-section checks)
//   CaseRun:      prepare                   collective, the DEM time step is chosen: models from
//                                           outside the DEM (the coupling's FEM part)
//                 add_walls                 after the case's own Walls, in component order
//                 check_state               the solver is set up; nothing is written yet
//                 attach                    add observers (CaseRun::add_observer) and outputs
//                 ... the time loop ...
//                 finish                    collective, after the last step
//                 summary                   rank 0: keys of summary.json
//                 report                    rank 0: after summary.json exists (plots, last lines)
// Every hook may throw tuberflow::InputError up to check_state (exit 2, nothing written).
#include "case/section.h"
#include "util/json.h"

#include "dem/walls.h"

#include <string>
#include <vector>

namespace tuberflow::apps
{
struct CaseSetup;
class CaseRun;

class CaseComponent
{
public:
  virtual ~CaseComponent() = default;

  /// The top-level subsection the component owns ("Paper1 rig", "Coupling").
  virtual std::string section() const = 0;
  /// Declares its keys (the caller has not entered the subsection).
  virtual void declare_parameters(prm::ParameterHandler& prm) const = 0;
  /// A key of its section that lists names (e.g. "parts" of Coupling), each the name of a
  /// subsection it declares in declare_named(); "" if none. Read like Walls/names: the case is
  /// declared and parsed until the names are stable (case_names.h).
  virtual std::string names_key() const { return {}; }
  /// Declares the subsections of `names` (the caller has not entered its section).
  virtual void declare_named(prm::ParameterHandler& prm, const std::vector<std::string>& names) const
  {
    (void)prm, (void)names;
  }
  /// Reads and validates its subsection (the caller has not entered it); throws InputError.
  virtual void parse_parameters(Section& s) = 0;
  /// Whether the component takes part in this case (machines: their `enable` key).
  virtual bool enabled() const = 0;

  /// After the case's own sections, before Interactions: register the particle and wall
  /// materials it uses (CaseSetup::use_particle_material ...), set the domain or gravity.
  virtual void configure(CaseSetup& c) { (void)c; }
  /// The whole case is read: checks across sections (e.g. the Bonds section it needs).
  virtual void check(const CaseSetup& c) const { (void)c; }
  /// Collective, before the walls are built, once the DEM time step [s] is chosen: creates what
  /// the component needs from outside the DEM (the coupling loads its FEM part here).
  virtual void prepare(CaseRun& run, double time_step) { (void)run, (void)time_step; }
  /// Appends its walls (after the case's own Walls and those of earlier components); the index
  /// of the first is walls.size() at the call.
  virtual void add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls)
  {
    (void)c, (void)walls;
  }
  /// Collective: the solver is set up with the initial state; checks that need it.
  virtual void check_state(CaseRun& run) { (void)run; }
  /// Collective: adds its observers and outputs to the run.
  virtual void attach(CaseRun& run) { (void)run; }
  /// Collective: after the last step (final measurements, own output files).
  virtual void finish(CaseRun& run) { (void)run; }
  /// Why a case with this component cannot continue from a checkpoint (`run --restart`), or
  /// nullptr if it can. A run stopped by a signal writes no checkpoint then (case_run.h).
  virtual const char* restart_refusal() const { return nullptr; }
  /// Rank 0: its keys of summary.json.
  virtual void summary(const CaseRun& run, util::Json& j) const { (void)run, (void)j; }
  /// Rank 0, after summary.json is written: plots, the closing lines on standard output.
  virtual void report(const CaseRun& run) const { (void)run; }
};
} // namespace tuberflow::apps
