#pragma once
// The plain DEM case: what `tuberflow run` does with a case that enables no machine, and what the
// Paper 1 rig builds on (paper1_rig/rig_machine.h). Its particles are the Insertion batches; its
// observers form the bonds at Bonds/formation time and write timeseries.csv and the snapshots;
// summary.json gets the headline results (particles, removed particles, contacts, kinetic energy,
// max overlap, neighbour rebuilds, rebalances, wall forces and torques, wall time, particle-steps
// per second, the bond counts per class).
#include "case/case_run.h"
#include "case/machine.h"

#include "dem/solver.h"

#include <string>

namespace tuberflow::apps
{
class BondFormation;

class GenericCase : public Machine
{
public:
  std::string section() const override { return ""; } // no section of its own
  void declare_parameters(prm::ParameterHandler&) const override {}
  void parse_parameters(Section&) override {}
  bool enabled() const override { return true; }

  void announce(const CaseRun& run) const override;
  void attach(CaseRun& run) override;
  void finish(CaseRun& run) override;
  void summary(const CaseRun& run, util::Json& j) const override;
  void report(const CaseRun& run) const override;

protected:
  /// Extra fields of the progress line (leading blanks included); none here.
  virtual std::string progress_fields(const CaseRun& run) const
  {
    (void)run;
    return {};
  }
  /// The statistics after the last step (finish()).
  const dem::SolverStats& final_stats() const { return final_; }

private:
  dem::SolverStats final_;
  const BondFormation* bonds_ = nullptr;
};
} // namespace tuberflow::apps
