#pragma once
// The Paper 2 soil-crushing and separating device as a machine (section `Paper2 separator`,
// `tuberflow separator`): the device's walls (separator_geometry.h) fed with a potato-soil
// agglomerate (a dem checkpoint, e.g. DIR/agglomerate.h5 of `tuberflow agglomerate`, imported at
// the inlet), tilted by turning gravity, run until every potato is in the collection device (plus
// a settle time) or the end time. summary.json:
//   debris_removal_rate [%] = 100 removed / all soil (soil_tracker.h);
//   bond_breakage_<class> [%] = 100 (intact at the start - intact at the end) / intact at the
//   start: the paper's "unbroken bonds recorded when the simulation was finished"; the bonds that
//   no longer exist are those broken on the device (stress or separation) and those carried out of
//   the box by removed soil (reported separately: intact + broken + lost with particles = at the
//   start); the counts of every soil sphere's fate; DIR/separator_timeseries.csv (Figure 9).
#include "case/machine.h"
#include "machines/paper2_separator/separator_sensors.h"
#include "machines/paper2_separator/separator_spec.h"

#include <vector>

namespace tuberflow::apps
{
/// The counts behind the three responses of a finished run (Table 7's percentages).
struct SeparatorResult
{
  long long soil = 0;         ///< soil spheres at the start
  long long soil_removed = 0; ///< of them, removed (debris removal rate = 100 removed / soil)
  /// Per bond class (BondSpec::soil_soil, BondSpec::potato_soil): intact at the start and at the
  /// end (breakage = 100 (start - end) / start).
  long long bonds_at_start[2] = {0, 0}, bonds_at_end[2] = {0, 0};

  /// 100 part / whole [%] (0 for an empty whole).
  static double percent(long long part, long long whole)
  {
    return whole > 0 ? 100.0 * double(part) / double(whole) : 0.0;
  }
  /// The responses as summary.json and the validation model give them [%].
  double debris_removal_rate() const { return percent(soil_removed, soil); }
  double bond_breakage(int q) const
  {
    return percent(bonds_at_start[q] - bonds_at_end[q], bonds_at_start[q]);
  }
};

class Paper2Separator : public Machine
{
public:
  std::string section() const override { return "Paper2 separator"; }
  void declare_parameters(prm::ParameterHandler& prm) const override
  {
    Paper2SeparatorSpec::declare_parameters(prm);
  }
  void parse_parameters(Section& s) override { spec_ = Paper2SeparatorSpec::parse_parameters(s); }
  bool enabled() const override { return spec_.enabled; }

  void configure(CaseSetup& c) override;
  void check(const CaseSetup& c) const override;
  void add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls) override;
  InitialState initial_state(const CaseSetup& c) override;
  void check_state(CaseRun& run) override;
  void announce(const CaseRun& run) const override;
  void attach(CaseRun& run) override;
  void finish(CaseRun& run) override;
  void summary(const CaseRun& run, util::Json& j) const override;
  void report(const CaseRun& run) const override;
  /// After finish().
  SeparatorResult result() const;

private:
  util::Json bonds_json() const;
  util::Json census_json() const;

  Paper2SeparatorSpec spec_;
  int first_blade_ = 0; ///< index of the first blade among the solver's walls
  int soil_material_ = 0;
  SeparatorStart start_;
  dem::BondCounts end_bonds_;
  const SeparatorSensors* sensors_ = nullptr;
};
/// The separator of a finished run (InputError naming `context` if the case was not one).
const Paper2Separator& separator_of(const RunResult& r, const std::string& context);
} // namespace tuberflow::apps
