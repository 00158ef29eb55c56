#pragma once
// The Paper 2 potato-soil agglomerate generation as a machine (section `Paper2 agglomerate`,
// `tuberflow agglomerate`): the trough and the load plane (agglomerate_geometry.h), the soil and
// potato fill, the stages (agglomerate_stages.h, which end the run: no Simulation/end time), the
// final state DIR/agglomerate.h5 (a dem checkpoint, the separator's input), summary.json with the
// counts against the paper's and DIR/stages.png (plot_agglomerate.py, needs matplotlib).
#include "case/machine.h"
#include "machines/paper2_agglomerate/agglomerate_spec.h"
#include "machines/paper2_agglomerate/agglomerate_stages.h"

#include <vector>

namespace tuberflow::apps
{
class Paper2Agglomerate : public Machine
{
public:
  std::string section() const override { return "Paper2 agglomerate"; }
  void declare_parameters(prm::ParameterHandler& prm) const override
  {
    Paper2AgglomerateSpec::declare_parameters(prm);
  }
  void parse_parameters(Section& s) override { spec_ = Paper2AgglomerateSpec::parse_parameters(s); }
  bool enabled() const override { return spec_.enabled; }

  void configure(CaseSetup& c) override;
  void check(const CaseSetup& c) const override;
  void add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls) override;
  InitialState initial_state(const CaseSetup& c) override;
  bool stops_at_end_time() const override { return false; }
  StateFile state_file() const override { return {"agglomerate.h5", true}; }
  void announce(const CaseRun& run) const override;
  void attach(CaseRun& run) override;
  void summary(const CaseRun& run, util::Json& j) const override;
  void report(const CaseRun& run) const override;

private:
  util::Json stage_json() const;
  util::Json load_json(const CaseRun& run) const;
  util::Json bed_json() const;
  util::Json bond_json() const;
  void plot(const CaseRun& run) const;

  Paper2AgglomerateSpec spec_;
  TroughWalls walls_;
  int soil_material_ = 0;
  long long soil_count_ = 0;
  std::vector<double> potato_masses_;
  double total_mass_ = 0; ///< soil and potatoes [kg]
  double soil_mass_ = 0;  ///< of one soil sphere [kg]
  const AgglomerateStages* stages_ = nullptr;
};
} // namespace tuberflow::apps
