#pragma once
// The measurement file format of the validation workflow (apps/validate/README.md, "Data format").
//
//   # comment lines start with '#'; blank lines are ignored
//   belt_speed_m_per_min,head_angle_deg,base_height_mm,tuber_count,observable,value,uncertainty,n,kind
//   60,20.0,1050,126,relative_throughput,83.1,1.5,5,mean
//   60,20.0,1050,126,omega_after_impact,14.2,,1,sample
//   60,20.0,1050,126,omega_after_impact,11.9,,1,sample
//
// One row per (setting, observable) for kind `mean` (value +- uncertainty, the standard error,
// from n measurements), one row per raw sample for kind `sample` (uncertainty empty, n 1 or
// empty). The columns observable, value, uncertainty, n, kind are required (any order); every
// other column is a numeric setting variable. Rows with identical setting values belong to the
// same setting. An observable has one kind throughout the file. Plain comma-separated fields,
// no quoting; whitespace around fields is ignored.
#include "validate/validation.h"

#include <string>
#include <vector>

namespace tuberflow::validate
{
/// Reads and checks a measurement file. Throws tuberflow::InputError "FILE:LINE: reason" for a
/// missing file or column, a non-numeric or non-finite number, an uncertainty that is negative,
/// zero or missing for a mean (or given for a sample), a bad n or kind, an observable whose kind
/// changes, a second mean row for the same setting and observable, a row without data, too few
/// samples of a sampled observable at a setting (minimum_samples_per_setting).
MeasurementSet read_measurements(const std::string& path);

/// At least this many raw samples per setting for a sampled observable: the standard deviation
/// needs two.
constexpr std::size_t minimum_samples_per_setting = 2;

/// Writes a measurement set in the format above (to PATH.tmp, then renamed). Comment lines
/// (without the '#') go first.
void write_measurements(const std::string& path, const MeasurementSet& data,
                        const std::vector<std::string>& comments);

/// Reads a settings file: a header of setting variable names and one numeric row per setting
/// (`#` comments allowed). Used by `validate synth`. Throws InputError "FILE:LINE: reason".
std::vector<Setting> read_settings(const std::string& path,
                                   std::vector<std::string>* variables = nullptr);

/// Shortest text that reads back as exactly v ("0.1", "1e-05", "83.125").
std::string format_number(double v);
} // namespace tuberflow::validate
