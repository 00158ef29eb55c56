// No silent defaults (apps/README.md): every `set` line of the bundled cases is removed in turn.
// The case must then stop with "PATH/key is not set; it is required", or the key must be one the
// README lists as keeping a default (effect off, model option, numerical control, structure).
// A physical key that quietly falls back to a built-in value fails this test, naming the line.
#include "case/case_setup.h"
#include "util/input_error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using tuberflow::InputError;

namespace
{
const std::string source_dir = TUBERFLOW_SOURCE_DIR;

std::string read_text(const fs::path& f)
{
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split_lines(const std::string& text)
{
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    lines.push_back(l);
  return lines;
}

std::string trim(const std::string& s)
{
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos)
    return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// The keys apps/README.md lists under "No silent defaults" as keeping a default: the `quoted`
/// names in the second column of its table.
std::set<std::string> allowed_defaults()
{
  const std::string readme = read_text(source_dir + "/apps/README.md");
  const auto start = readme.find("## No silent defaults");
  std::set<std::string> keys;
  if (start == std::string::npos)
    return keys;
  for (const auto& line : split_lines(readme.substr(start)))
  {
    if (line.rfind("| ", 0) != 0)
      continue;
    const auto col = line.find('|', 2);
    for (auto a = line.find('`', col); a != std::string::npos; a = line.find('`', a + 1))
    {
      const auto b = line.find('`', a + 1);
      keys.insert(line.substr(a + 1, b - a - 1));
      a = b;
    }
  }
  return keys;
}

struct SetLine
{
  std::size_t index; ///< line index in the file (from 0)
  std::string path;  ///< "Section/Sub/key"
  std::string key;
};

/// The `set` lines of a .prm text with the subsection path they are in.
std::vector<SetLine> set_lines(const std::vector<std::string>& lines)
{
  std::vector<SetLine> out;
  std::vector<std::string> stack;
  for (std::size_t i = 0; i < lines.size(); ++i)
  {
    const std::string l = trim(lines[i].substr(0, lines[i].find('#')));
    if (l.rfind("subsection ", 0) == 0)
      stack.push_back(trim(l.substr(11)));
    else if (l == "end" && !stack.empty())
      stack.pop_back();
    else if (l.rfind("set ", 0) == 0)
    {
      const std::string key = trim(l.substr(4, l.find('=') - 4));
      std::string path;
      for (const auto& s : stack)
        path += s + "/";
      out.push_back({i, path + key, key});
    }
  }
  return out;
}

std::string join_without(const std::vector<std::string>& lines, std::size_t skip)
{
  std::string s;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (i != skip)
      s += lines[i] + "\n";
  return s;
}

/// "" when the case reads, else the InputError's message.
std::string read_error(const fs::path& case_file)
{
  try
  {
    tuberflow::apps::read_case(case_file.string(), {});
  }
  catch (const InputError& e)
  {
    return e.what();
  }
  return "";
}

/// A copy of the source tree's inputs/ and tests/data/ (files are edited in place).
fs::path copy_inputs(const std::string& name)
{
  const fs::path root = fs::temp_directory_path() / ("tuberflow_no_silent_defaults_" + name);
  fs::remove_all(root);
  fs::create_directories(root / "tests");
  fs::copy(source_dir + "/inputs", root / "inputs", fs::copy_options::recursive);
  fs::copy(source_dir + "/tests/data", root / "tests" / "data", fs::copy_options::recursive);
  return root;
}

/// Removes each `set` line of `files` (relative to `root`) in turn and reads `case_file`.
void check_case(const fs::path& root, const std::string& case_file,
                const std::vector<std::string>& files)
{
  const std::set<std::string> allowed = allowed_defaults();
  ASSERT_FALSE(allowed.empty()) << "apps/README.md has no 'No silent defaults' table";
  ASSERT_EQ(read_error(root / case_file), "") << "the bundled case itself must read";
  // A key set in two of the files (a run file overriding its device file) stays set when one
  // line goes: such keys are not tried.
  std::map<std::string, int> times_set;
  for (const auto& f : files)
    for (const auto& s : set_lines(split_lines(read_text(root / f))))
      ++times_set[s.path];
  int required = 0, defaulted = 0, not_read = 0;
  for (const auto& f : files)
  {
    const std::string original = read_text(root / f);
    const std::vector<std::string> lines = split_lines(original);
    for (const auto& s : set_lines(lines))
    {
      if (times_set[s.path] > 1)
        continue;
      std::ofstream(root / f) << join_without(lines, s.index);
      const std::string error = read_error(root / case_file);
      std::ofstream(root / f) << original;
      if (error.find(s.path + " is not set; it is required") != std::string::npos)
      {
        ++required;
        continue;
      }
      if (error.empty())
      {
        // Unused here (the interaction of two materials that never meet)? Then a value that
        // matches no pattern still reads.
        std::vector<std::string> garbled = lines;
        garbled[s.index] = "set " + s.key + " = @not a value@";
        std::ofstream(root / f) << join_without(garbled, lines.size());
        const bool unused = read_error(root / case_file).empty();
        std::ofstream(root / f) << original;
        if (unused)
        {
          ++not_read;
          continue;
        }
      }
      ++defaulted;
      EXPECT_TRUE(allowed.count(s.key))
          << f << ":" << s.index + 1 << ": without `set " << s.key << "` (" << s.path << ") "
          << (error.empty() ? "the case reads with a built-in default"
                            : "the case fails with: " + error)
          << "; a physical key must be required, or listed in apps/README.md";
    }
  }
  EXPECT_GT(required, 0);
  std::cout << case_file << ": " << required << " keys required, " << defaulted
            << " with a listed default, " << not_read << " not read in this case\n";
}
} // namespace

TEST(NoSilentDefaults, Demo)
{
  check_case(copy_inputs("demo"), "inputs/demo.prm", {"inputs/demo.prm"});
}

TEST(NoSilentDefaults, Paper1RigSetting)
{
  check_case(copy_inputs("rig"), "inputs/paper1/v60_a20.0_L_set1.prm",
             {"inputs/paper1/v60_a20.0_L_set1.prm", "inputs/paper1/rig.prm"});
}

TEST(NoSilentDefaults, Paper2SeparatorRun)
{
  const fs::path root = copy_inputs("separator");
  // The run names the agglomerate `tuberflow agglomerate` writes; reading the case only checks
  // that the file exists.
  fs::create_directories(root / "out/paper2/agglomerate");
  std::ofstream(root / "out/paper2/agglomerate/agglomerate.h5") << "";
  check_case(root, "inputs/paper2/runs/t6_run03.prm",
             {"inputs/paper2/runs/t6_run03.prm", "inputs/paper2/separator.prm",
              "inputs/paper2/materials.prm"});
}

TEST(NoSilentDefaults, Paper2Agglomerate)
{
  check_case(copy_inputs("agglomerate"), "inputs/paper2/agglomerate.prm",
             {"inputs/paper2/agglomerate.prm", "inputs/paper2/materials.prm"});
}

TEST(NoSilentDefaults, BondedCase)
{
  check_case(copy_inputs("bonds"), "tests/data/bond_agglomerate.prm",
             {"tests/data/bond_agglomerate.prm"});
}
