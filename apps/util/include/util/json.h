#pragma once
// JSON for every file tuberflow writes (summary.json, report.json, rsm.json): the value type is
// nlohmann::ordered_json (Debian's nlohmann-json3-dev; keys keep their insertion order), the text
// layout is ours: two-space indentation, arrays of numbers or strings on one line (a histogram or
// a list of samples stays one line), numbers in their shortest round-trip form, integers as
// integers, non-finite numbers as null.
#include <nlohmann/json.hpp>

#include <string>

namespace tuberflow::util
{
using Json = nlohmann::ordered_json;

/// The text of `j`, nested levels indented by two more spaces than `indent`.
std::string json_text(const Json& j, int indent = 0);

/// Writes json_text(j) and a newline to `path` + ".part", then renames it to `path`.
void write_json(const std::string& path, const Json& j);
} // namespace tuberflow::util
