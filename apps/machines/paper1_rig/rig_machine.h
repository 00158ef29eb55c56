#pragma once
// The Paper 1 validation rig as a machine (section `Paper1 rig`): a plain DEM case
// (case/generic_case.h) with the rig's walls (rig_geometry.h), its tubers placed on the belt, its
// sensors (rig_sensors.h) and stop criterion, and the paper's two measurements in summary.json:
// relative_throughput (Eq. 2, by mass; also by count) and omega_after_impact (mean, std, samples,
// histogram); every sample also in DIR/omega_samples.csv.
#include "case/generic_case.h"
#include "machines/paper1_rig/rig_spec.h"

#include <memory>
#include <vector>

namespace tuberflow::apps
{
class RigSensors;

/// The rig's results of a finished run.
struct RigResult
{
  Paper1RigSpec spec;
  bool belt_empty = false;              ///< every tuber retained or gone before the end time
  double relative_throughput = 0;       ///< T_rel by mass (Eq. 2) [%]
  double relative_throughput_count = 0; ///< ... by count [%]
  long long omega_samples = 0;
  std::vector<double> omega_values; ///< every sample, in tuber id order [rad/s]
  long long retained_tubers = 0;
  double retained_mass = 0;             ///< [kg]
  double omega_mean = 0, omega_std = 0; ///< [rad/s] (0 without samples)
};

class Paper1Rig : public GenericCase
{
public:
  std::string section() const override { return "Paper1 rig"; }
  void declare_parameters(prm::ParameterHandler& prm) const override
  {
    Paper1RigSpec::declare_parameters(prm);
  }
  void parse_parameters(Section& s) override { spec_ = Paper1RigSpec::parse_parameters(s); }
  bool enabled() const override { return spec_.enabled; }

  void configure(CaseSetup& c) override;
  void add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls) override;
  InitialState initial_state(const CaseSetup& c) override;
  void attach(CaseRun& run) override;
  void finish(CaseRun& run) override;
  void summary(const CaseRun& run, util::Json& j) const override;
  void report(const CaseRun& run) const override;

  const Paper1RigSpec& spec() const { return spec_; }
  const RigResult& result() const { return result_; }

protected:
  std::string progress_fields(const CaseRun& run) const override;

private:
  Paper1RigSpec spec_;
  int plate_wall_ = -1; ///< index of the impact plate among the solver's walls
  RigSensors* sensors_ = nullptr;
  RigResult result_;
};

/// The rig of a finished run (InputError naming `context` if the case was not a rig case).
const Paper1Rig& rig_of(const RunResult& r, const std::string& context);
} // namespace tuberflow::apps
