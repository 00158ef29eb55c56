// The driver `validate_main` with the analytic model: synth -> loop writes the whole report
// (JSON, HTML, PNGs, calibrated .prm fragment) and the one-line verdict; bad input is an
// InputError before anything is written; a failed report leaves nothing behind.
#include "analytic_model.h"
#include "util/input_error.h"
#include "util/command.h"
#include "test_helpers.h"
#include "validate/validate_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace tuberflow;
using namespace tuberflow::validate;
using namespace tuberflow::validate::test;
namespace fs = std::filesystem;

namespace
{
const std::string prm = data_dir + "/analytic.prm";

int run(const apps::Args& args, std::string* out = nullptr)
{
  ensure_mpi();
  testing::internal::CaptureStdout();
  int code = -1;
  try
  {
    code = validate_main(args, MPI_COMM_WORLD, analytic::factory());
  }
  catch (...)
  {
    const std::string text = testing::internal::GetCapturedStdout();
    if (out)
      *out = text;
    throw;
  }
  const std::string text = testing::internal::GetCapturedStdout();
  if (out)
    *out = text;
  return code;
}

/// Synthetic data with a hidden effect, through the command line.
std::string synth(const std::string& name, const std::string& hidden, int seed)
{
  const std::string path = work_dir + "/" + name + ".csv";
  apps::Args a = {"synth",         prm,
                  "--settings",    data_dir + "/paper1_settings.csv",
                  "--output",      path,
                  "--seed",        std::to_string(seed),
                  "--realisation", "Analytic model/seed=1001"};
  if (!hidden.empty())
    a.insert(a.end(), {"--hidden", hidden});
  EXPECT_EQ(run(a), 0);
  return path;
}

std::string slurp(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
} // namespace

TEST(UnitDriver, LoopFindsTheHiddenEffectAndWritesTheReport)
{
  const std::string data =
      synth("cli_rolling", "Interactions/potato-steel/rolling friction=0.055", 21);
  const std::string dir = work_dir + "/cli_loop";
  fs::remove_all(dir);
  std::string out;
  EXPECT_EQ(run({"loop", prm, "--data", data, "--output", dir, "--sample-error", "0.05"}, &out), 0);
  EXPECT_NE(out.find("effect found: rolling_resistance, chi2/dof before "), std::string::npos)
      << out;
  for (const char* f : {"report.json", "report.html", "calibrated.prm", "error_history.png",
                        "measured_vs_simulated.png", "residuals.png",
                        "histograms_omega_after_impact.png", "candidates.png"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".staging"), std::string::npos) << e.path();
  const std::string json = slurp(dir + "/report.json");
  EXPECT_NE(json.find("\"verdict\": \"effect_found\""), std::string::npos);
  EXPECT_NE(json.find("\"error_history\""), std::string::npos);
  const std::string html = slurp(dir + "/report.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("Failures"), std::string::npos);
  const std::string fragment = slurp(dir + "/calibrated.prm");
  EXPECT_NE(
      fragment.find(
          "subsection Interactions\n  subsection potato-steel\n    set rolling friction = 0.05"),
      std::string::npos)
      << fragment;
}

TEST(UnitDriver, SubcommandsAndExitCodes)
{
  const std::string none = synth("cli_null", "", 22);
  const std::string spread = synth("cli_spread", "Materials/potato/mass spread=0.25", 23);
  std::string out;
  // baseline data: compare passes, diagnose reports nothing missing
  EXPECT_EQ(
      run({"compare", prm, "--data", none, "--output", work_dir + "/cli_compare", "--no-plots"},
          &out),
      0);
  EXPECT_NE(out.find("the model passes"), std::string::npos) << out;
  EXPECT_EQ(run({"diagnose", prm, "--data", none, "--output", work_dir + "/cli_diag_null",
                 "--no-plots", "--sample-error", "0.05"},
                &out),
            0);
  EXPECT_NE(out.find("nothing is missing"), std::string::npos) << out;
  // hidden spread: compare fails, calibrate the right effect with Nelder-Mead
  EXPECT_EQ(
      run({"compare", prm, "--data", spread, "--output", work_dir + "/cli_compare2", "--no-plots"}),
      1);
  EXPECT_EQ(
      run({"calibrate", prm, "--data", spread, "--effect", "mass_spread", "--method", "nelder-mead",
           "--output", work_dir + "/cli_cal", "--no-plots", "--sample-error", "0.05"},
          &out),
      0);
  EXPECT_NE(out.find("calibrated mass_spread: Materials/potato/mass spread = 0.2"),
            std::string::npos)
      << out;
  EXPECT_TRUE(fs::exists(work_dir + "/cli_cal/calibrated.prm"));
  // synth is deterministic
  const std::string again = synth("cli_null_again", "", 22);
  const auto body = [](const std::string& s) { return s.substr(s.find("belt_speed")); };
  EXPECT_EQ(body(slurp(none)), body(slurp(again)));
}

TEST(UnitDriver, OutOfCatalogueLoopNamesNoEffect)
{
  const std::string data = synth("cli_crowding", "Analytic model/crowding=0.5", 24);
  std::string out;
  EXPECT_EQ(run({"loop", prm, "--data", data, "--output", work_dir + "/cli_crowding", "--no-plots",
                 "--sample-error", "0.05"},
                &out),
            1);
  EXPECT_NE(out.find("no candidate explains the residual"), std::string::npos) << out;
}

TEST(UnitDriver, BadInputIsAnInputErrorAndWritesNothing)
{
  const std::string dir = work_dir + "/cli_bad";
  fs::remove_all(dir);
  const std::string data = work_dir + "/cli_bad.csv";
  std::ofstream(data) << "v,observable,value,uncertainty,n,kind\n20,T,50,-1,5,mean\n";
  const std::vector<apps::Args> bad = {
      {},
      {"frobnicate", prm},
      {"compare"},
      {"compare", prm},
      {"compare", work_dir + "/no_such.prm", "--data", data},
      {"compare", prm, "--data", work_dir + "/no_such.csv", "--output", dir},
      {"compare", prm, "--data", data, "--output", dir},
      {"compare", prm, "--data", data, "--output", dir, "--ks-p", "2"},
      {"compare", prm, "--data", data, "--output", dir, "--bogus"},
      {"compare", prm, "--data", data, "--output", dir, "--set", "nokey"},
      {"calibrate", prm, "--data", data, "--output", dir},
      {"synth", prm, "--output", work_dir + "/x.csv"},
      {"compare", prm, "--data", data, "--output", dir, "--groups", "5"},
  };
  for (const auto& a : bad)
  {
    std::string joined;
    for (const auto& s : a)
      joined += s + " ";
    EXPECT_THROW(run(a), InputError) << joined;
  }
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_THROW(run({"--help"}), apps::HelpRequested);
  EXPECT_THROW(run({"loop", "--help"}), apps::HelpRequested);
}

TEST(UnitDriver, FailedPlottingLeavesNoReport)
{
  const std::string data = synth("cli_plotfail", "", 25);
  const std::string dir = work_dir + "/cli_plotfail";
  fs::remove_all(dir);
  EXPECT_THROW(
      run({"compare", prm, "--data", data, "--output", dir, "--python", "/nonexistent/python3"}),
      std::runtime_error);
  EXPECT_FALSE(fs::exists(dir));
  // into an existing directory: nothing new appears, old files stay
  fs::create_directories(dir);
  std::ofstream(dir + "/keep.txt") << "x";
  EXPECT_THROW(
      run({"compare", prm, "--data", data, "--output", dir, "--python", "/nonexistent/python3"}),
      std::runtime_error);
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir))
    ++n;
  EXPECT_EQ(n, 1u);
}
