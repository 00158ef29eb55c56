#pragma once
// Dominant frequency of a sampled free vibration from its crossings of the mid-level
// (max + min) / 2, located by linear interpolation between samples.
#include <vector>

namespace tuberflow::fem
{
/// Returns f = (n_crossings - 1) / (2 (t_last - t_first)) [Hz], or 0 if fewer than 3 crossings.
double frequency_from_crossings(const std::vector<double>& times, const std::vector<double>& values);
} // namespace tuberflow::fem
