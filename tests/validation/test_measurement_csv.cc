// The measurement file format: a valid file with several observables and settings, a round trip,
// and every kind of malformed file rejected with FILE:LINE and the reason.
#include "util/input_error.h"
#include "validate/measurement_csv.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

using namespace tuberflow;
using namespace tuberflow::validate;
using namespace tuberflow::validate::test;

namespace
{
const std::string header =
    "belt_speed_m_per_min,head_angle_deg,observable,value,uncertainty,n,kind\n";

/// Reading `text` throws an InputError starting with "PATH:LINE:" and containing `why`.
void expect_rejected(const std::string& name, const std::string& text, int line,
                     const std::string& why)
{
  const std::string path = write_file("bad_" + name + ".csv", text);
  try
  {
    read_measurements(path);
    ADD_FAILURE() << name << ": accepted";
  }
  catch (const InputError& e)
  {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ":" + std::to_string(line) + ": ", 0), 0u) << name << ": " << msg;
    EXPECT_NE(msg.find(why), std::string::npos) << name << ": " << msg;
  }
}
} // namespace

TEST(UnitMeasurementCsv, ReadsSeveralObservablesAndSettings)
{
  const std::string path = write_file(
      "good.csv", "# Paper 1 style data\n"
                  "\n"
                  "head_angle_deg, belt_speed_m_per_min ,kind,observable,value,uncertainty,n\n"
                  "20.0,60,mean,relative_throughput,83.1,1.5,5\n"
                  "20,60,sample,omega_after_impact,14.2,,1\n"
                  "20,60,sample,omega_after_impact,11.9,,\n"
                  "22.5,20,mean,relative_throughput,+41,2.0,3\r\n"
                  "20,60,sample,omega_after_impact,1.3e1,,1\n");
  const MeasurementSet m = read_measurements(path);
  EXPECT_EQ(m.variables, (std::vector<std::string>{"head_angle_deg", "belt_speed_m_per_min"}));
  ASSERT_EQ(m.settings.size(), 2u);
  EXPECT_EQ(m.observables.at("relative_throughput"), Kind::mean);
  EXPECT_EQ(m.observables.at("omega_after_impact"), Kind::sample);
  const MeasuredSetting& a = m.settings[0];
  EXPECT_EQ(a.line, 4);
  EXPECT_EQ(a.setting.get("belt_speed_m_per_min"), 60);
  EXPECT_EQ(a.means.at("relative_throughput").value, 83.1);
  EXPECT_EQ(a.means.at("relative_throughput").uncertainty, 1.5);
  EXPECT_EQ(a.means.at("relative_throughput").n, 5);
  EXPECT_EQ(a.samples.at("omega_after_impact"), (std::vector<double>{14.2, 11.9, 13.0}));
  EXPECT_EQ(m.settings[1].means.at("relative_throughput").value, 41);
  EXPECT_TRUE(m.settings[1].samples.empty()); // a setting may lack an observable

  // round trip
  const std::string copy = work_dir + "/roundtrip.csv";
  write_measurements(copy, m, {"copy"});
  const MeasurementSet r = read_measurements(copy);
  ASSERT_EQ(r.settings.size(), 2u);
  EXPECT_EQ(r.settings[0].samples, m.settings[0].samples);
  EXPECT_EQ(r.settings[1].means.at("relative_throughput").uncertainty, 2.0);
}

TEST(UnitMeasurementCsv, RejectsMalformedFilesWithTheLine)
{
  const std::string ok = "20,60,relative_throughput,80,1.5,5,mean\n";
  expect_rejected("empty", "# nothing\n", 1, "no header line");
  expect_rejected("missing_columns", "# c\nbelt_speed_m_per_min,observable,value\n" + ok, 2,
                  "missing column(s) 'uncertainty', 'n', 'kind'");
  expect_rejected("duplicate_column", "a,a,observable,value,uncertainty,n,kind\n" + ok, 1,
                  "appears twice");
  expect_rejected("no_setting_column", "observable,value,uncertainty,n,kind\nx,1,1,1,mean\n", 1,
                  "no setting columns");
  expect_rejected("no_rows", header, 1, "no data rows");
  expect_rejected("field_count", header + ok + "20,60,relative_throughput,80,1.5\n", 3,
                  "5 fields, but the header on line 1 has 7");
  expect_rejected("setting_not_numeric", header + "fast,60,relative_throughput,80,1.5,5,mean\n", 2,
                  "setting column 'belt_speed_m_per_min': 'fast' is not a finite number");
  expect_rejected("value_not_numeric", header + "20,60,relative_throughput,80%,1.5,5,mean\n", 2,
                  "column 'value': '80%' is not a finite number");
  expect_rejected("value_nan", header + "20,60,relative_throughput,nan,1.5,5,mean\n", 2,
                  "not a finite number");
  expect_rejected("negative_uncertainty",
                  header + ok + "20,65,relative_throughput,80,-1.5,5,mean\n", 3,
                  "-1.5 is negative");
  expect_rejected("zero_uncertainty", header + "20,60,relative_throughput,80,0,5,mean\n", 2,
                  "0 is not allowed");
  expect_rejected("missing_uncertainty", header + "20,60,relative_throughput,80,,5,mean\n", 2,
                  "a 'mean' row needs its standard error");
  expect_rejected("sample_with_uncertainty", header + "20,60,omega,12,0.5,1,sample\n", 2,
                  "must be empty for a 'sample' row");
  expect_rejected("bad_n", header + "20,60,relative_throughput,80,1.5,2.5,mean\n", 2,
                  "'2.5' is not a whole number");
  expect_rejected("zero_n", header + "20,60,relative_throughput,80,1.5,0,mean\n", 2,
                  "not a whole number >= 1");
  expect_rejected("missing_n", header + "20,60,relative_throughput,80,1.5,,mean\n", 2,
                  "column 'n' is empty");
  expect_rejected("sample_n", header + "20,60,omega,12,,3,sample\n", 2, "must be 1 or empty");
  expect_rejected("bad_kind", header + "20,60,relative_throughput,80,1.5,5,average\n", 2,
                  "'average' is neither 'mean' nor 'sample'");
  expect_rejected(
      "inconsistent_kinds",
      header + ok +
          "20,60,omega,12,,1,sample\n20,60,omega,13,,1,sample\n30,60,omega,12,0.4,4,mean\n",
      5, "has kind 'mean' here but kind 'sample' on line 3");
  expect_rejected("setting_without_data", header + ok + "40,60,,,,,\n", 3, "has no data");
  expect_rejected("empty_value", header + "20,60,relative_throughput,,1.5,5,mean\n", 2,
                  "no data for 'relative_throughput'");
  expect_rejected("empty_observable", header + "20,60,,80,1.5,5,mean\n", 2,
                  "'observable' is empty");
  expect_rejected("bad_observable", header + "20,60,rel throughput,80,1.5,5,mean\n", 2,
                  "is not a name");
  expect_rejected("duplicate_mean",
                  header + ok +
                      "20,60,omega,12,,1,sample\n20.0,60,relative_throughput,81,1.5,5,mean\n",
                  4, "a second 'mean' row for 'relative_throughput'");
  expect_rejected("one_sample", header + ok + "20,60,omega,12,,1,sample\n", 3, "has only 1 sample");
  expect_rejected("quoted", header + "20,60,\"relative_throughput\",80,1.5,5,mean\n", 2,
                  "quoted fields");
}

TEST(UnitMeasurementCsv, MissingFileIsAnInputError)
{
  EXPECT_THROW(read_measurements(work_dir + "/no_such_file.csv"), InputError);
}

TEST(UnitMeasurementCsv, SettingsFile)
{
  std::vector<std::string> vars;
  const auto s = paper1_settings(&vars);
  EXPECT_EQ(s.size(), 23u);
  EXPECT_EQ(vars.size(), 6u);
  EXPECT_EQ(s[3].get("repetitions"), 3);
  EXPECT_EQ(s[22].get("mean_tuber_mass_g"), 124.2);
  const std::string bad = write_file("bad_settings.csv", "a,b\n1,2\n1,x\n");
  try
  {
    read_settings(bad);
    ADD_FAILURE();
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find(bad + ":3: column 'b': 'x'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_settings(write_file("dup_settings.csv", "a,b\n1,2\n1,2\n")), InputError);
}

TEST(UnitMeasurementCsv, ShortestRoundTripNumbers)
{
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(83.125), "83.125");
  EXPECT_EQ(format_number(20.0), "20");
  for (double v : {1.0 / 3.0, 1e-300, 6.02214076e23, -0.0375})
    EXPECT_EQ(std::stod(format_number(v)), v);
}
