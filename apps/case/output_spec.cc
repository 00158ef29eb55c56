#include "case/output_spec.h"

#include <algorithm>
#include <cmath>

namespace tuberflow::apps
{
void OutputSpec::declare_parameters(prm::ParameterHandler& prm)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection("Output");
  prm.declare_entry("snapshot interval", "0", Patterns::Double(0),
                    "Simulated time between HDF5/XDMF particle snapshots [s]; 0: none.");
  prm.declare_entry("time series interval", "0", Patterns::Double(0),
                    "Simulated time between rows of timeseries.csv [s]; 0: every 100 steps.");
  prm.declare_entry("checkpoint interval", "0", Patterns::Double(0),
                    "Simulated time between checkpoints [s]; 0: final checkpoint only.");
  prm.declare_entry("final checkpoint", "true", Patterns::Bool(),
                    "Write checkpoint.h5 at the end (restart and state comparisons).");
  prm.declare_entry("progress interval", "2", Patterns::Double(0),
                    "Wall-clock seconds between progress lines on standard output.");
  prm.leave_subsection();
}

OutputSpec OutputSpec::parse_parameters(Section& s)
{
  OutputSpec o;
  s.enter("Output");
  o.snapshot_interval = s.real("snapshot interval");
  o.time_series_interval = s.real("time series interval");
  o.checkpoint_interval = s.real("checkpoint interval");
  o.final_checkpoint = s.boolean("final checkpoint");
  o.progress_interval = s.real("progress interval");
  s.leave();
  return o;
}

long long steps_per(double interval, double dt)
{
  return interval > 0 ? std::max(1LL, static_cast<long long>(std::llround(interval / dt))) : 0;
}
} // namespace tuberflow::apps
