#pragma once
// Candidate effects as data: declared in a catalogue file (--catalogue FILE) or on the command line
// (--candidate), resolved against the base model (baselines are the base case's values; the
// bounds must be values the model accepts). apps/validate/README.md, "Adding an effect".
//
// A catalogue file is a deal.II-style parameter file:
//
//   subsection Candidate effects
//     set names = rolling_resistance, mass_spread
//     subsection rolling_resistance
//       set description  = coefficient of rolling resistance tuber-steel
//       set keys         = Interactions/potato-steel/rolling friction
//       set lower bounds = 0
//       set upper bounds = 0.3
//       set probe steps  = 0.05
//     end
//     ...
//   end
//
// An effect with several parameters lists several keys, and as many bounds and steps, in order.
// Every key is required: there are no defaults. The baseline of a parameter is not written in
// the file: it is the base case's value of the key (or the value a --set gives it).
//
// A selection key of the model (one with named options, e.g. Paper1 rig/tuber shape =
// clump|sphere) is a switch: its effect has that one key and, instead of bounds and steps, the
// options to try in place of the base case's:
//
//     subsection spherical_tubers
//       set description = tubers as single spheres instead of six-sphere clumps
//       set keys        = Paper1 rig/tuber shape
//       set choices     = sphere
//     end
//
// A Bool key is a selection of false and true. Several keys switch together, one option each
// (keys = Paper1 rig/compliant belt, Coupling/enable; choices = true, true).
#include "validate/validation.h"

#include <string>
#include <vector>

namespace tuberflow::validate
{
/// One parameter of a declared effect, before its baseline is known.
struct DeclaredParameter
{
  std::string key;
  double lower = 0, upper = 0, probe_step = 0;
  /// A switch's options to try (names, in order); empty for a numeric parameter.
  std::vector<std::string> choices = {};
};

/// An effect as declared; `origin` says where ("catalogue.prm:12", "--candidate ...").
struct DeclaredEffect
{
  std::string name, description, origin;
  std::vector<DeclaredParameter> parameters;
};

/// Reads a catalogue file; throws InputError naming the file, the line or the key, the value and
/// what is allowed (an unknown key, a missing key, a bad number, lists of unequal length).
std::vector<DeclaredEffect> read_catalogue_file(const std::string& path);

/// One --candidate "NAME,KEY,LOWER,UPPER,STEP" (a one-parameter effect) or "NAME,KEY,CHOICE"
/// (a switch; several choices separated by '|'); throws InputError.
DeclaredEffect parse_candidate(const std::string& text);

/// The catalogue of the declared effects: each parameter's baseline is model.base_value(key),
/// and the model must accept both bounds (model.check_value). Throws InputError naming the
/// effect, its origin and the key when the model has no such numeric key, rejects a bound, or the
/// baseline lies outside the bounds; for a switch, when the key is no selection key of the model
/// (model.choices), a choice is not one of its options or is the base case's own.
EffectCatalogue resolve(const std::vector<DeclaredEffect>& declared, const Model& model);
} // namespace tuberflow::validate
