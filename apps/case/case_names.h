#pragma once
// The names of a case's named entities (materials, walls with their motion segments, insertion
// batches). The keys a case declares depend on them, so reading a case is a fixed point: declare
// with the names known so far, parse leniently, read the names, repeat until they are stable,
// then declare and parse strictly (case_setup.cc).
#include "util/prm_reader.h"

#include <map>
#include <string>
#include <vector>

namespace tuberflow::apps
{
struct CaseNames
{
  std::vector<std::string> materials, walls, insertions;
  std::map<std::string, std::vector<std::string>> segments; ///< per wall
  bool operator==(const CaseNames& o) const
  {
    return materials == o.materials && walls == o.walls && insertions == o.insertions &&
           segments == o.segments;
  }

  /// The names as parsed; segment lists only of walls already declared in `declared`.
  static CaseNames read(prm::ParameterHandler& prm, const CaseNames& declared);
  /// InputError unless every name list holds distinct, non-empty names without '/' or '-'.
  void check() const;
};
} // namespace tuberflow::apps
