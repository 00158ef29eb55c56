#pragma once
// What `tuberflow rsm` writes: rsm.json (machine-readable; read by rsm_plots.py and the tests) and
// a plain-text report of the fits, ANOVA tables and optimum (rsm.txt and the terminal).
#include "rsm/rsm_analysis.h"

#include <string>

namespace tuberflow::apps::rsm
{
/// The JSON document (layout in apps/rsm/README.md).
std::string rsm_json(const RsmAnalysis& a);
/// The text report.
std::string rsm_text(const RsmAnalysis& a);
} // namespace tuberflow::apps::rsm
