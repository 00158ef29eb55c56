#pragma once
// DIR/stages.png of `tuberflow agglomerate`: plot_agglomerate.py (written next to the outputs)
// plots the plane force, the trough reaction, the plane height and the bonds against time from
// DIR/timeseries.csv and DIR/summary.json, with matplotlib.
#include <string>

namespace tuberflow::apps
{
/// Rank 0, after summary.json is written: writes DIR/plot_agglomerate.py and runs it with
/// `python`; prints a warning (and writes no plot) when that fails.
void plot_agglomerate(const std::string& python, const std::string& dir);
} // namespace tuberflow::apps
