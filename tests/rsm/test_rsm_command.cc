// `tuberflow rsm` through its C++ entry point: bad data is an InputError (exit code 2 in main())
// whose message names the file, the line and the problem, and nothing is written; --help; the
// plot step is skipped, not failed, without a usable python.
#include "util/command.h"
#include "rsm/csv_table.h"
#include "rsm/rsm_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using tuberflow::InputError;
using tuberflow::apps::rsm_command;

namespace
{
const std::string data_dir = TUBERFLOW_RSM_TEST_DATA;

fs::path scratch(const std::string& name)
{
  const fs::path p = fs::path(TUBERFLOW_RSM_TEST_WORK) / name;
  fs::remove_all(p);
  return p;
}

/// Runs the command on a bad file: expects InputError containing every part, and no output.
void expect_input_error(const std::string& file, const std::vector<std::string>& parts,
                        std::vector<std::string> extra = {})
{
  const fs::path out = scratch("bad_" + fs::path(file).stem().string());
  std::vector<std::string> args = {"--data", file, "--output", out.string(), "--no-plots"};
  args.insert(args.end(), extra.begin(), extra.end());
  try
  {
    rsm_command(args, MPI_COMM_SELF);
    ADD_FAILURE() << file << ": no InputError";
  }
  catch (const InputError& e)
  {
    const std::string what = e.what();
    for (const auto& p : parts)
      EXPECT_NE(what.find(p), std::string::npos) << "message lacks '" << p << "': " << what;
  }
  EXPECT_FALSE(fs::exists(out)) << "output written for bad input " << file;
}

std::string bad(const std::string& name)
{
  return data_dir + "/" + name;
}
} // namespace

TEST(RsmCommandBadData, MisnamedColumn)
{
  expect_input_error(bad("misnamed_column.csv"),
                     {"misnamed_column.csv:2: ", "no factor column 'blade_speed_m_s'",
                      "did you mean 'blade_speed'?"});
}

TEST(RsmCommandBadData, MissingColumn)
{
  expect_input_error(bad("missing_column.csv"),
                     {"missing_column.csv:1: ", "no factor column 'chain_speed_m_s'"});
}

TEST(RsmCommandBadData, HintsOnlyForNearMisses)
{
  const tuberflow::apps::rsm::CsvTable t =
      tuberflow::apps::rsm::read_csv_table(bad("missing_column.csv"));
  auto message = [&](const std::string& name)
  {
    try
    {
      t.require_column(name, "factor");
    }
    catch (const InputError& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // chain_speed_m_s is absent, and blade_speed_m_s is a different quantity: no hint
  EXPECT_EQ(message("chain_speed_m_s").find("did you mean"), std::string::npos)
      << message("chain_speed_m_s");
  EXPECT_NE(message("blade_sped_m_s").find("did you mean 'blade_speed_m_s'?"),
            std::string::npos); // typo
  EXPECT_NE(message("tilt_angle").find("did you mean 'tilt_angle_deg'?"),
            std::string::npos); // no unit
  EXPECT_NE(message("debris_rate").find("did you mean 'debris_removal_rate'?"),
            std::string::npos); // word dropped
  EXPECT_EQ(t.require_column("tilt_angle_deg", "factor"), 0);
}

TEST(RsmCommandBadData, MissingResponseGivenOnCommandLine)
{
  expect_input_error(bad("../../../inputs/paper2/table7.csv"),
                     {"table7.csv:10: ", "no response column 'debris_rate'",
                      "did you mean 'debris_removal_rate'?"},
                     {"--responses", "debris_rate"});
}

TEST(RsmCommandBadData, NonNumericCell)
{
  expect_input_error(bad("non_numeric.csv"), {"non_numeric.csv:7: ", "column 'debris_removal_rate'",
                                              "'9x.1' is not a finite number"});
}

TEST(RsmCommandBadData, EmptyCell)
{
  expect_input_error(bad("empty_cell.csv"),
                     {"empty_cell.csv:5: ", "column 'bond_breakage_soil_soil'", "empty cell"});
}

TEST(RsmCommandBadData, RaggedRow)
{
  expect_input_error(bad("ragged_row.csv"),
                     {"ragged_row.csv:9: ", "5 cells", "header (line 2) has 6 columns"});
}

TEST(RsmCommandBadData, TooFewRunsForTheQuadratic)
{
  expect_input_error(bad("too_few_runs.csv"), {"too_few_runs.csv:11: ", "only 10 runs (lines 2-11)",
                                               "10 terms", "at least 11 runs"});
}

TEST(RsmCommandBadData, FactorHeldConstant)
{
  expect_input_error(
      bad("constant_factor.csv"),
      {"constant_factor.csv:1: ", "factor 'chain_speed_m_s' (column 3) is held constant at 0.302",
       "all 17 runs (lines 2-18)"});
}

TEST(RsmCommandBadData, FactorWithOnlyTwoLevels)
{
  expect_input_error(bad("two_levels.csv"),
                     {"two_levels.csv:1: ", "factor 'chain_speed_m_s'",
                      "only the two values 0.151 and 0.453", "at least three levels"});
}

TEST(RsmCommandBadData, DuplicateHeaderName)
{
  expect_input_error(
      bad("duplicate_header.csv"),
      {"duplicate_header.csv:1: ", "duplicate column name 'tilt_angle_deg' (columns 1 and 6)"});
}

TEST(RsmCommandBadData, MissingFile)
{
  expect_input_error(bad("no_such_file.csv"), {"no_such_file.csv", "cannot open"});
}

TEST(RsmCommandBadData, EmptyFile)
{
  const fs::path dir = scratch("empty_file");
  fs::create_directories(dir);
  const std::string f = (dir / "empty.csv").string();
  std::ofstream(f) << "# only a comment\n\n";
  expect_input_error(f, {"empty.csv:2: ", "no header line"});
}

TEST(RsmCommandBadData, NoDataLines)
{
  const fs::path dir = scratch("no_rows");
  fs::create_directories(dir);
  const std::string f = (dir / "header_only.csv").string();
  std::ofstream(f) << "tilt_angle_deg,blade_speed_m_s,chain_speed_m_s,debris_removal_rate,"
                      "bond_breakage_potato_soil,bond_breakage_soil_soil\n";
  expect_input_error(f, {"header_only.csv:1: ", "no data lines"});
}

TEST(RsmCommandBadArguments, OptionsAreChecked)
{
  const std::string t7 = bad("../../../inputs/paper2/table7.csv");
  const fs::path out = scratch("bad_args");
  EXPECT_THROW(rsm_command({"--output", out.string()}, MPI_COMM_SELF), InputError);
  EXPECT_THROW(rsm_command({"--data", t7}, MPI_COMM_SELF), InputError);
  EXPECT_THROW(rsm_command({"--data", t7, "--output", out.string(), "--frobnicate"}, MPI_COMM_SELF),
               InputError);
  EXPECT_THROW(rsm_command({"--data", t7, "--output", out.string(), "--importance", "nonsense=2"},
                           MPI_COMM_SELF),
               InputError);
  EXPECT_THROW(rsm_command({"--data", t7, "--output", out.string(), "--importance",
                            "debris_removal_rate=-1"},
                           MPI_COMM_SELF),
               InputError);
  EXPECT_THROW(rsm_command({"--data", t7, "--output", out.string(), "--grid", "4"}, MPI_COMM_SELF),
               InputError);
  EXPECT_THROW(rsm_command({"--data", t7, "--output", out.string(), "--limits",
                            "debris_removal_rate=100:90"},
                           MPI_COMM_SELF),
               InputError);
  EXPECT_THROW(
      rsm_command({"--data", t7, "--output", out.string(), "--limits", "debris_removal_rate=90"},
                  MPI_COMM_SELF),
      InputError);
  EXPECT_THROW(rsm_command({"--data", t7, "--output", out.string(), "--factors",
                            "tilt_angle_deg,tilt_angle_deg"},
                           MPI_COMM_SELF),
               InputError);
  EXPECT_FALSE(fs::exists(out));
}

TEST(RsmCommand, HelpIsHelpRequested)
{
  EXPECT_THROW(rsm_command({"--help"}, MPI_COMM_SELF), tuberflow::apps::HelpRequested);
}

TEST(RsmCommand, PlotsSkippedWithoutPython)
{
  const fs::path out = scratch("no_python");
  testing::internal::CaptureStdout();
  const int code = rsm_command({"--data", bad("../../../inputs/paper2/table7.csv"), "--output",
                                out.string(), "--python", "/nonexistent/python3"},
                               MPI_COMM_SELF);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, 0);
  EXPECT_NE(printed.find("plots skipped: /nonexistent/python3 not found"), std::string::npos)
      << printed;
  EXPECT_TRUE(fs::exists(out / "rsm.json"));
  EXPECT_TRUE(fs::exists(out / "rsm.txt"));
  EXPECT_FALSE(fs::exists(out / "rsm.json.part"));
  EXPECT_FALSE(fs::exists(out / "plots"));
}

TEST(RsmCommand, PlotsSkippedWithoutMatplotlib)
{
  // /bin/false stands for a python that cannot import matplotlib
  const fs::path out = scratch("no_matplotlib");
  testing::internal::CaptureStdout();
  const int code = rsm_command({"--data", bad("../../../inputs/paper2/table7.csv"), "--output",
                                out.string(), "--python", "/bin/false"},
                               MPI_COMM_SELF);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, 0);
  EXPECT_NE(printed.find("plots skipped: /bin/false has no matplotlib"), std::string::npos)
      << printed;
  EXPECT_TRUE(fs::exists(out / "rsm.json"));
}
