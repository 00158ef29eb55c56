#pragma once
// A reader for deal.II's .prm parameter format (subsection / set key = value / end, # comments,
// trailing-backslash continuation), with the subset of deal.II's ParameterHandler interface and
// Patterns that the DEM cases use, and the same error messages.
//
// Why not dealii::ParameterHandler itself: loading libdeal.ii maps ~200 shared libraries and
// costs ~142 MB of resident memory before the first particle exists, more than a whole
// 100,000-sphere LIGGGHTS run. The DEM path therefore does not link deal.II; the FEM parts do,
// and read the very same file format with the real ParameterHandler.
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace tuberflow::prm
{
/// A value pattern: matches a string and describes itself as deal.II does.
class Pattern
{
public:
  virtual ~Pattern() = default;
  virtual bool match(const std::string& value) const = 0;
  virtual std::string description() const = 0;
  /// The options of a selection pattern (a Bool: false, true), in declared order; empty for any
  /// other pattern.
  virtual std::vector<std::string> options() const { return {}; }
  virtual std::unique_ptr<Pattern> clone() const = 0;
};

namespace Patterns
{
constexpr double max_double = 1.7976931348623157e308;
constexpr long long max_int = 2147483647;

class Double : public Pattern
{
public:
  explicit Double(double lo = -max_double, double hi = max_double) : lo_(lo), hi_(hi) {}
  bool match(const std::string& v) const override;
  std::string description() const override;
  std::unique_ptr<Pattern> clone() const override { return std::make_unique<Double>(*this); }

private:
  double lo_, hi_;
};

class Integer : public Pattern
{
public:
  explicit Integer(long long lo = -max_int, long long hi = max_int) : lo_(lo), hi_(hi) {}
  bool match(const std::string& v) const override;
  std::string description() const override;
  std::unique_ptr<Pattern> clone() const override { return std::make_unique<Integer>(*this); }

private:
  long long lo_, hi_;
};

class Bool : public Pattern
{
public:
  bool match(const std::string& v) const override { return v == "true" || v == "false"; }
  std::string description() const override { return "[Bool]"; }
  /// A Bool is a selection of two options (validate: a switch candidate).
  std::vector<std::string> options() const override { return {"false", "true"}; }
  std::unique_ptr<Pattern> clone() const override { return std::make_unique<Bool>(*this); }
};

class Anything : public Pattern
{
public:
  bool match(const std::string&) const override { return true; }
  std::string description() const override { return "[Anything]"; }
  std::unique_ptr<Pattern> clone() const override { return std::make_unique<Anything>(*this); }
};

/// One of the '|'-separated words.
class Selection : public Pattern
{
public:
  explicit Selection(const std::string& options);
  bool match(const std::string& v) const override;
  std::string description() const override;
  std::vector<std::string> options() const override { return options_; }
  std::unique_ptr<Pattern> clone() const override { return std::make_unique<Selection>(*this); }

private:
  std::string text_;
  std::vector<std::string> options_;
};

/// Comma-separated list of `min`..`max` entries each matching `inner`.
class List : public Pattern
{
public:
  explicit List(const Pattern& inner, unsigned min = 0, unsigned max = 4294967295u)
      : inner_(inner.clone()), min_(min), max_(max)
  {
  }
  List(const List& o) : inner_(o.inner_->clone()), min_(o.min_), max_(o.max_) {}
  bool match(const std::string& v) const override;
  std::string description() const override;
  std::unique_ptr<Pattern> clone() const override { return std::make_unique<List>(*this); }

private:
  std::unique_ptr<Pattern> inner_;
  unsigned min_, max_;
};
} // namespace Patterns

/// One logical line of a .prm file: a comment ('#' to the end of the line) removed, a line ending
/// in '\' joined with the next one (with a blank), trimmed.
struct LogicalLine
{
  int line = 0; ///< the line it starts on (from 1)
  std::string text;
};

/// The non-blank logical lines of `in` (the one .prm tokenizer: ParameterHandler::parse_input and
/// apps/validate's read_prm_values read through it); `lines` gets the number of physical lines.
std::vector<LogicalLine> read_logical_lines(std::istream& in, int& lines);

/// Splits at commas and trims each piece (deal.II's Utilities::split_string_list); "" -> {}.
std::vector<std::string> split_string_list(const std::string& s, char delimiter = ',');

class ParameterHandler
{
public:
  enum OutputStyle
  {
    PRM
  };

  void enter_subsection(const std::string& name);
  void leave_subsection();
  /// Declares a key in the current subsection; the default must match the pattern.
  void declare_entry(const std::string& name, const std::string& default_value, const Pattern& pattern,
                     const std::string& documentation);
  /// Reads a .prm file. Unknown keys or subsections are errors unless skip_undefined. Throws
  /// tuberflow::InputError naming the file and line.
  void parse_input(const std::string& filename, const std::string& last_line = "", bool skip_undefined = false);
  /// Sets a key of the current subsection (validated); throws InputError.
  void set(const std::string& name, const std::string& value);

  std::string get(const std::string& name) const;
  /// The description of the key's pattern ("[Double 0...1 (inclusive)]").
  std::string pattern_description(const std::string& name) const;
  double get_double(const std::string& name) const;
  long long get_integer(const std::string& name) const;
  bool get_bool(const std::string& name) const;
  /// The value of a declared key by its full path from the top ("Section/Sub/key"), whatever the
  /// current subsection; nullptr when no such key is declared. Does not create subsections.
  const std::string* find(const std::string& path) const;
  /// The options of the key at this full path if its pattern is a selection; empty otherwise
  /// (also for an undeclared key).
  std::vector<std::string> selection_options(const std::string& path) const;

  void clear();
  void print_parameters(std::ostream& out, OutputStyle style = PRM) const;

private:
  struct Entry
  {
    std::string value, documentation;
    std::shared_ptr<Pattern> pattern;
  };
  struct Section
  {
    std::map<std::string, Entry> entries;
    std::map<std::string, Section> subsections;
    std::vector<std::string> entry_order, section_order;
  };
  Section& current();
  const Section& current() const;
  const Entry& entry(const std::string& name) const;
  /// The entry at a full path ("Section/Sub/key"); nullptr when none is declared.
  const Entry* find_entry(const std::string& path) const;
  void print(std::ostream& out, const Section& s, int indent) const;
  /// One `set key = value` line (`where` prefixes messages); an undeclared key is skipped or an error.
  void set_from_file(const std::string& line, const std::string& where, bool skip_undefined);
  /// One `include file` line of `filename`.
  void include(const std::string& line, const std::string& filename, const std::string& where, bool skip_undefined);

  Section root_;
  std::vector<std::string> path_;
};
} // namespace tuberflow::prm
