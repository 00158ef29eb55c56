#include "validate/measurement_csv.h"
#include "util/csv.h"
#include "util/text.h"

#include "util/input_error.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace tuberflow::validate
{
namespace
{
const char* const required_columns[] = {"observable", "value", "uncertainty", "n", "kind"};


using Row = util::CsvRow;

/// The rows of a plain CSV file (no quoting; util/csv.h).
std::vector<Row> read_rows(const std::string& path) { return util::read_csv(path, util::CsvQuotes::reject).rows; }

bool parse_double(const std::string& s, double& v) { return util::parse_finite(s, v); }

class Located
{
public:
  Located(const std::string& path, int line) : where_(path + ":" + std::to_string(line) + ": ") {}
  [[noreturn]] void fail(const std::string& why) const { throw InputError(where_ + why); }

private:
  std::string where_;
};

std::map<std::string, std::size_t> header_columns(const std::string& path, const Row& header)
{
  const Located at(path, header.line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.cells.size(); ++i)
  {
    const std::string& name = header.cells[i];
    if (name.empty())
      at.fail("column " + std::to_string(i + 1) + " of the header has no name");
    if (!col.emplace(name, i).second)
      at.fail("column '" + name + "' appears twice in the header");
  }
  return col;
}

bool valid_name(const std::string& s)
{
  return !s.empty() && std::all_of(s.begin(), s.end(),
                                   [](char c) {
                                     return std::isalnum(static_cast<unsigned char>(c)) ||
                                            c == '_' || c == '-' || c == '.';
                                   });
}

std::vector<double> key_of(const Setting& s)
{
  std::vector<double> k;
  for (const auto& [name, v] : s.variables)
    k.push_back(v);
  return k;
}
} // namespace

std::string format_number(double v) { return util::shortest(v); }

namespace
{
/// Reads a measurement file row by row into a MeasurementSet (see measurement_csv.h).
class MeasurementReader
{
public:
  MeasurementReader(const std::string& path, const Row& header);
  void row(const Row& row);
  /// Every sampled observable has enough samples at every setting.
  void check_sample_counts() const;
  MeasurementSet data;

private:
  Setting setting_of(const Row& row, const Located& at) const;
  Kind kind_of(const Row& row, const Located& at, const std::string& observable);
  void add_mean(MeasuredSetting& ms, const Row& row, const Located& at,
                const std::string& observable, double value, double n_value, const Setting& s);
  const std::string& field(const Row& row, const char* c) const { return row.cells[col_.at(c)]; }

  std::string path_;
  const Row& header_;
  std::map<std::string, std::size_t> col_;
  std::vector<std::size_t> setting_cols_;
  std::map<std::vector<double>, std::size_t> index_; ///< setting values -> data.settings index
  std::map<std::string, int> kind_line_;             ///< observable -> line that fixed its kind
  std::map<std::pair<std::size_t, std::string>, int> sample_line_; ///< first sample line
};

MeasurementReader::MeasurementReader(const std::string& path, const Row& header)
    : path_(path), header_(header), col_(header_columns(path, header))
{
  const Located at_header(path, header.line);
  std::string missing;
  for (const char* c : required_columns)
    if (!col_.count(c))
      missing += std::string(missing.empty() ? "" : ", ") + "'" + c + "'";
  if (!missing.empty())
    at_header.fail("missing column(s) " + missing +
                   "; required: observable, value, uncertainty, n, kind (every other column is a "
                   "numeric setting variable)");
  data.source = path;
  for (std::size_t i = 0; i < header.cells.size(); ++i)
    if (std::find(std::begin(required_columns), std::end(required_columns), header.cells[i]) ==
        std::end(required_columns))
    {
      data.variables.push_back(header.cells[i]);
      setting_cols_.push_back(i);
    }
  if (data.variables.empty())
    at_header.fail("no setting columns: at least one numeric setting variable (e.g. "
                   "belt_speed_m_per_min) must identify the settings");
}

Setting MeasurementReader::setting_of(const Row& row, const Located& at) const
{
  Setting s;
  for (std::size_t k = 0; k < setting_cols_.size(); ++k)
  {
    double v;
    const std::string& text = row.cells[setting_cols_[k]];
    if (!parse_double(text, v))
      at.fail("setting column '" + data.variables[k] + "': '" + text +
              "' is not a finite number (setting variables are numeric)");
    s.variables[data.variables[k]] = v;
  }
  return s;
}

Kind MeasurementReader::kind_of(const Row& row, const Located& at, const std::string& observable)
{
  const std::string& kind_text = field(row, "kind");
  Kind kind = Kind::mean;
  if (kind_text == "sample")
    kind = Kind::sample;
  else if (kind_text != "mean")
    at.fail("column 'kind': '" + kind_text + "' is neither 'mean' nor 'sample'");
  if (const auto it = data.observables.find(observable); it == data.observables.end())
  {
    data.observables[observable] = kind;
    kind_line_[observable] = row.line;
  }
  else if (it->second != kind)
    at.fail("observable '" + observable + "' has kind '" + kind_text + "' here but kind '" +
            to_string(it->second) + "' on line " + std::to_string(kind_line_[observable]) +
            "; an observable has one kind throughout the file");
  return kind;
}

void MeasurementReader::add_mean(MeasuredSetting& ms, const Row& row, const Located& at,
                                 const std::string& observable, double value, double n_value,
                                 const Setting& s)
{
  const std::string& u_text = field(row, "uncertainty");
  double u;
  if (u_text.empty())
    at.fail("column 'uncertainty' is empty; a 'mean' row needs its standard error");
  if (!parse_double(u_text, u))
    at.fail("column 'uncertainty': '" + u_text + "' is not a finite number");
  if (u < 0)
    at.fail("column 'uncertainty': " + u_text + " is negative; a standard error is > 0");
  if (u == 0)
    at.fail("column 'uncertainty': 0 is not allowed; residuals are divided by it (give the "
            "standard error, > 0)");
  if (field(row, "n").empty())
    at.fail("column 'n' is empty; a 'mean' row states how many measurements it averages");
  if (const auto prev = ms.means.find(observable); prev != ms.means.end())
    at.fail("a second 'mean' row for '" + observable + "' at setting (" + s.label() +
            "); the first is on line " + std::to_string(prev->second.line));
  ms.means[observable] = {value, u, static_cast<int>(n_value), row.line};
}

void MeasurementReader::row(const Row& row)
{
  const Located at(path_, row.line);
  if (row.cells.size() != header_.cells.size())
    at.fail(std::to_string(row.cells.size()) + " fields, but the header on line " +
            std::to_string(header_.line) + " has " + std::to_string(header_.cells.size()));
  const Setting s = setting_of(row, at);
  const std::string& observable = field(row, "observable");
  const std::string& value_text = field(row, "value");
  if (observable.empty() && value_text.empty())
    at.fail("setting (" + s.label() + ") has no data: columns 'observable' and 'value' are empty");
  if (observable.empty())
    at.fail("column 'observable' is empty");
  if (!valid_name(observable))
    at.fail("observable '" + observable + "' is not a name (letters, digits, '_', '-', '.')");
  if (value_text.empty())
    at.fail("setting (" + s.label() + ") has no data for '" + observable +
            "': column 'value' is empty");
  double value;
  if (!parse_double(value_text, value))
    at.fail("column 'value': '" + value_text + "' is not a finite number");
  const Kind kind = kind_of(row, at, observable);
  const std::string& n_text = field(row, "n");
  double n_value = 1;
  if (!n_text.empty() &&
      (!parse_double(n_text, n_value) || n_value != std::floor(n_value) || n_value < 1))
    at.fail("column 'n': '" + n_text + "' is not a whole number >= 1");
  auto [it, inserted] = index_.emplace(key_of(s), data.settings.size());
  if (inserted)
  {
    MeasuredSetting ms;
    ms.setting = s;
    ms.line = row.line;
    data.settings.push_back(std::move(ms));
  }
  MeasuredSetting& ms = data.settings[it->second];
  if (kind == Kind::mean)
    return add_mean(ms, row, at, observable, value, n_value, s);
  if (!field(row, "uncertainty").empty())
    at.fail("column 'uncertainty' must be empty for a 'sample' row (one raw sample; the "
            "spread comes from the samples themselves)");
  if (n_value != 1)
    at.fail("column 'n' of a 'sample' row must be 1 or empty (one row = one sample)");
  ms.samples[observable].push_back(value);
  sample_line_.emplace(std::make_pair(it->second, observable), row.line);
}

void MeasurementReader::check_sample_counts() const
{
  for (const auto& [key, line] : sample_line_)
  {
    const MeasuredSetting& ms = data.settings[key.first];
    if (ms.samples.at(key.second).size() < minimum_samples_per_setting)
      Located(path_, line)
          .fail("observable '" + key.second + "' has only " +
                std::to_string(ms.samples.at(key.second).size()) + " sample at setting (" +
                ms.setting.label() + "); a sampled observable needs >= " +
                std::to_string(minimum_samples_per_setting) + " samples per setting");
  }
}
} // namespace

MeasurementSet read_measurements(const std::string& path)
{
  const std::vector<Row> rows = read_rows(path);
  if (rows.empty())
    throw InputError(path + ":1: the file has no header line (empty or only comments); expected "
                            "setting columns and observable,value,uncertainty,n,kind");
  MeasurementReader reader(path, rows.front());
  if (rows.size() == 1)
    Located(path, rows.front().line).fail("no data rows after the header");
  for (std::size_t r = 1; r < rows.size(); ++r)
    reader.row(rows[r]);
  reader.check_sample_counts();
  return std::move(reader.data);
}

void write_measurements(const std::string& path, const MeasurementSet& data,
                        const std::vector<std::string>& comments)
{
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out)
      throw std::runtime_error("cannot write " + tmp);
    for (const auto& c : comments)
      out << "# " << c << "\n";
    for (const auto& v : data.variables)
      out << v << ",";
    out << "observable,value,uncertainty,n,kind\n";
    for (const auto& ms : data.settings)
    {
      std::string prefix;
      for (const auto& v : data.variables)
        prefix += format_number(ms.setting.get(v)) + ",";
      for (const auto& [obs, m] : ms.means)
        out << prefix << obs << "," << format_number(m.value) << "," << format_number(m.uncertainty)
            << "," << m.n << ",mean\n";
      for (const auto& [obs, list] : ms.samples)
        for (double x : list)
          out << prefix << obs << "," << format_number(x) << ",,1,sample\n";
    }
    if (!out.flush())
      throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

std::vector<Setting> read_settings(const std::string& path, std::vector<std::string>* variables)
{
  const std::vector<Row> rows = read_rows(path);
  if (rows.empty())
    throw InputError(path + ":1: the file has no header line (empty or only comments)");
  const Row& header = rows.front();
  header_columns(path, header); // names present and unique
  if (rows.size() == 1)
    Located(path, header.line).fail("no settings after the header");
  std::vector<Setting> settings;
  std::set<std::vector<double>> seen;
  for (std::size_t r = 1; r < rows.size(); ++r)
  {
    const Located at(path, rows[r].line);
    if (rows[r].cells.size() != header.cells.size())
      at.fail(std::to_string(rows[r].cells.size()) + " fields, but the header on line " +
              std::to_string(header.line) + " has " + std::to_string(header.cells.size()));
    Setting s;
    for (std::size_t i = 0; i < header.cells.size(); ++i)
    {
      double v;
      if (!parse_double(rows[r].cells[i], v))
        at.fail("column '" + header.cells[i] + "': '" + rows[r].cells[i] +
                "' is not a finite number (setting variables are numeric)");
      s.variables[header.cells[i]] = v;
    }
    if (!seen.insert(key_of(s)).second)
      at.fail("setting (" + s.label() + ") appears twice");
    settings.push_back(std::move(s));
  }
  if (variables)
    *variables = header.cells;
  return settings;
}
} // namespace tuberflow::validate
