#pragma once
// Typed, range-checked reads of a .prm file whose errors name the full key path, the value and
// the allowed range; declaration helpers; --set overrides. The reader of every case section.
#include "util/input_error.h"
#include "util/prm_reader.h"

#include "dem/vec3.h"

#include <limits>
#include <string>
#include <vector>

namespace tuberflow::apps
{
constexpr double inf = std::numeric_limits<double>::infinity();

/// Declares a 3-vector key (three comma-separated numbers).
void declare_vec(prm::ParameterHandler& prm, const std::string& key, const std::string& def,
                 const std::string& doc);
/// "a|b|c" for a Selection pattern of names ("(none defined)" for none).
std::string selection(const std::vector<std::string>& names);

/// A key without a default: its declared value is "" (not set), any other value must match
/// `inner`. Every typed read of Section (real, integer, in_range, positive, vec, required_text)
/// of a key that is not set is an InputError "PATH/key is not set; it is required, ...". For
/// every physical quantity that has no value right for every case (apps/case/README.md, "No
/// silent defaults"): a key read only in some configurations (the radius of a cylinder wall) is
/// required only there.
class Required : public prm::Pattern
{
public:
  explicit Required(const prm::Pattern& inner) : inner_(inner.clone()) {}
  Required(const Required& o) : inner_(o.inner_->clone()) {}
  bool match(const std::string& v) const override;
  std::string description() const override { return inner_->description(); }
  std::vector<std::string> options() const override { return inner_->options(); }
  std::unique_ptr<prm::Pattern> clone() const override { return std::make_unique<Required>(*this); }

private:
  std::unique_ptr<prm::Pattern> inner_;
};

/// A Selection that must be given (materials): Required(Selection(options)).
class RequiredSelection : public Required
{
public:
  explicit RequiredSelection(const std::string& options)
      : Required(prm::Patterns::Selection(options))
  {
  }
};

/// Declares a required 3-vector key (three comma-separated numbers, no default).
void declare_required_vec(prm::ParameterHandler& prm, const std::string& key,
                          const std::string& doc);

/// Applies "a/b/key=value" overrides to prm (entering subsections a, b). With skip_undefined,
/// keys not (yet) declared are ignored; otherwise they are an InputError.
void apply_overrides(prm::ParameterHandler& prm, const std::vector<std::string>& overrides,
                     bool skip_undefined);

/// Reads values of the current subsection path, with messages naming "Path/To/key".
class Section
{
public:
  explicit Section(prm::ParameterHandler& prm) : prm_(prm) {}
  void enter(const std::string& s)
  {
    prm_.enter_subsection(s);
    path_.push_back(s);
  }
  void leave()
  {
    prm_.leave_subsection();
    path_.pop_back();
  }
  std::string path(const std::string& key) const;

  std::string text(const std::string& key) { return prm_.get(key); }
  double real(const std::string& key);
  long long integer(const std::string& key);
  bool boolean(const std::string& key);
  dem::Vec3 vec(const std::string& key);
  dem::Vec3 unit_vec(const std::string& key); ///< normalised; zero vector is an error
  double positive(const std::string& key) { return in_range(key, 0, inf, true, true); }
  /// Value must lie in the interval from lo to hi; *_open excludes that end.
  double in_range(const std::string& key, double lo, double hi, bool lo_open, bool hi_open);
  /// A RequiredSelection entry: InputError "PATH/key is not set; it is required, one of
  /// `allowed`" when empty.
  std::string required_text(const std::string& key, const std::string& allowed);
  /// As in_range for a free-text entry that must be given (empty = not set).
  double required_in_range(const std::string& key, double lo, double hi, bool lo_open,
                           bool hi_open);

  /// InputError "PATH/key is not set; it is required, `allowed`" when the key is not set.
  void require(const std::string& key, const std::string& allowed);

private:
  double check(const std::string& key, const std::string& text, double v, double lo, double hi,
               bool lo_open, bool hi_open);
  prm::ParameterHandler& prm_;
  std::vector<std::string> path_;
};
} // namespace tuberflow::apps
