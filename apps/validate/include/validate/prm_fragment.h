#pragma once
// .prm fragments: calibrated overrides written as deal.II parameter-file text,
//
//   subsection Interactions
//     subsection potato-steel
//       set rolling friction = 0.0551
//     end
//   end
//
// from key paths "Interactions/potato-steel/rolling friction"; and a reader of the (subsection /
// set / end) structure into key paths, for models that only need values (the tests' analytic
// stand-in), on the .prm tokenizer of util/prm_reader.h (which also parses with patterns).
#include "validate/validation.h"

#include <map>
#include <string>
#include <vector>

namespace tuberflow::validate
{
/// The fragment text; overrides with the same subsection path share one block, in order of
/// first appearance. Comment lines (without '#') go on top. Throws InputError for a key path
/// with an empty component, or a key containing '=' or '#'. A key of `selections` is written
/// as its option's name (its value is the option number, validation.h).
std::string prm_fragment(const Overrides& overrides, const std::vector<std::string>& comments = {},
                         const SelectionOptions& selections = {});

/// Writes prm_fragment() to path (via path.tmp and a rename).
void write_prm_fragment(const std::string& path, const Overrides& overrides,
                        const std::vector<std::string>& comments = {});

/// Reads `subsection` / `set key = value` / `end` lines into "Section/Sub/key" -> "value".
/// '#' starts a comment, a trailing '\' continues a line. Throws InputError "FILE:LINE: ..."
/// for unbalanced subsections or malformed lines.
std::map<std::string, std::string> read_prm_values(const std::string& path);

/// "--set"-style text "Section/key=value" -> override; throws InputError naming the text.
Override parse_override(const std::string& text);
/// "Section/key=value" -> (key, value text), the value not interpreted (a selection's option is
/// resolved against the model: option_number); throws InputError for a malformed key or text.
std::pair<std::string, std::string> split_override(const std::string& text);
} // namespace tuberflow::validate
