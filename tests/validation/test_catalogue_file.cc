// Candidate effects as data (validate/catalogue_file.h): a catalogue file and --candidate are read
// as written, the baseline is the base model's value of the key (not a number in the file), and
// every kind of bad declaration is an InputError that names the file or option, the effect and
// the key.
#include "validate/catalogue_file.h"

#include "analytic_model.h"
#include "util/input_error.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

using namespace tuberflow;
using namespace tuberflow::validate;

namespace
{
const std::string data_dir = TUBERFLOW_VALIDATION_TEST_DATA;
const std::string work_dir = TUBERFLOW_VALIDATION_WORK;

std::string write_file(const std::string& name, const std::string& text)
{
  const std::string path = work_dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

/// A catalogue with a one- and a two-parameter effect; analytic.prm sets the sample fraction to
/// 0.25 and leaves compliance and damping at the model's default 0.
const char* const good_catalogue = R"(# two effects
subsection Candidate effects
  set names = sampling, belt
  subsection sampling
    set description  = fraction of the tubers whose spin is sampled
    set keys         = Analytic model/sample fraction   # [-]
    set lower bounds = 0.1
    set upper bounds = 0.9
    set probe steps  = 0.05
  end
  subsection belt
    set description  = compliant belt: compliance, damping
    set keys         = Walls/belt/compliance, Walls/belt/damping ratio
    set lower bounds = 0, 0
    set upper bounds = 1, 0.8
    set probe steps  = 0.05, 0.04
  end
end
)";

Model analytic_model()
{
  return analytic::make_model(data_dir + "/analytic.prm");
}

/// The InputError message of f(), or "" when f does not throw one.
template <class F>
std::string input_error(F f)
{
  try
  {
    f();
  }
  catch (const InputError& e)
  {
    return e.what();
  }
  return "";
}

/// The message contains the part (the message is shown when it does not).
void expect_contains(const std::string& message, const std::string& part)
{
  EXPECT_NE(message.find(part), std::string::npos) << "message: " << message << "\nlacks: " << part;
}

/// Resolves a catalogue that differs from good_catalogue by one replaced line.
std::string error_of_variant(const std::string& from, const std::string& to)
{
  std::string text = good_catalogue;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const std::string path = write_file("variant_catalogue.prm", text);
  return input_error([&] { resolve(read_catalogue_file(path), analytic_model()); });
}
} // namespace

TEST(ValidationCatalogueFile, EffectsAreReadAsWrittenWithTheBaseModelsValues)
{
  const std::string path = write_file("good_catalogue.prm", good_catalogue);
  const EffectCatalogue c = resolve(read_catalogue_file(path), analytic_model());
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].name, "sampling");
  EXPECT_EQ(c[0].description, "fraction of the tubers whose spin is sampled");
  ASSERT_EQ(c[0].parameters.size(), 1u);
  const EffectParameter& p = c[0].parameters[0];
  EXPECT_EQ(p.key, "Analytic model/sample fraction");
  EXPECT_EQ(p.baseline, 0.25) << "the value of analytic.prm, not of the model's defaults";
  EXPECT_EQ(p.lower, 0.1);
  EXPECT_EQ(p.upper, 0.9);
  EXPECT_EQ(p.probe_step, 0.05);
  ASSERT_EQ(c[1].parameters.size(), 2u);
  EXPECT_EQ(c[1].parameters[1].key, "Walls/belt/damping ratio");
  EXPECT_EQ(c[1].parameters[1].baseline, 0.0);
  EXPECT_EQ(c[1].parameters[1].upper, 0.8);
  EXPECT_EQ(c[1].parameters[1].probe_step, 0.04);
  EXPECT_NE(c[1].origin.find("good_catalogue.prm: Candidate effects/belt"), std::string::npos);
  EXPECT_NO_THROW(check_catalogue(c));
}

TEST(ValidationCatalogueFile, BadDeclarationsNameTheFileTheEffectAndTheKey)
{
  // a misspelt key: the parser's message with file and line
  expect_contains(error_of_variant("set probe steps  = 0.05\n", "set probe step = 0.05\n"),
                  "No entry with name <probe step>");
  // a required key left out
  expect_contains(error_of_variant("    set description  = fraction of the tubers whose spin is sampled\n", ""),
                  "Candidate effects/sampling/description is not set");
  // lists of unequal length
  expect_contains(error_of_variant("set upper bounds = 1, 0.8", "set upper bounds = 1"),
                  "Candidate effects/belt/upper bounds = 1: 1 values for 2 keys");
  expect_contains(error_of_variant("set lower bounds = 0.1", "set lower bounds = low"),
                  "'low' is not a finite number");
  // a key the model does not have, and a bound the model rejects
  expect_contains(error_of_variant("Analytic model/sample fraction", "Analytic model/sample fractoin"),
                  "effect 'sampling', key 'Analytic model/sample fractoin': not a parameter");
  expect_contains(error_of_variant("set upper bounds = 0.9", "set upper bounds = 20"),
                  "sample fraction = 20 must lie in (0, 10]");
  // the baseline (analytic.prm: 0.25) outside the bounds
  expect_contains(error_of_variant("set lower bounds = 0.1", "set lower bounds = 0.3"),
                  "the base case's value 0.25 (the baseline) lies outside the bounds [0.3, 0.9]");
  expect_contains(error_of_variant("set names = sampling, belt", "set names = sampling, belt-2"),
                  "'belt-2' is not a name");
  expect_contains(input_error([] { read_catalogue_file(work_dir + "/no_such_catalogue.prm"); }),
                  "no_such_catalogue.prm: no such file");
}

TEST(ValidationCatalogueFile, CandidateOptionIsOneParameterEffect)
{
  const DeclaredEffect d = parse_candidate("belt_slip, Walls/belt/compliance, 0, 0.5, 0.05");
  EXPECT_EQ(d.name, "belt_slip");
  ASSERT_EQ(d.parameters.size(), 1u);
  EXPECT_EQ(d.parameters[0].key, "Walls/belt/compliance");
  EXPECT_EQ(d.parameters[0].lower, 0.0);
  EXPECT_EQ(d.parameters[0].upper, 0.5);
  EXPECT_EQ(d.parameters[0].probe_step, 0.05);
  expect_contains(input_error([] { parse_candidate("a,Walls/belt/compliance,0,1"); }),
                  "expected NAME,KEY,LOWER,UPPER,STEP (5 fields) or, for a selection key, "
                  "NAME,KEY,CHOICE[|CHOICE...] (3 fields); got 4");
  expect_contains(input_error([] { parse_candidate("a,Walls/belt/compliance,0,one,0.1"); }),
                  "UPPER 'one' is not a finite number");
  // upper below lower is caught when resolved
  expect_contains(input_error([] { resolve({parse_candidate("a,Walls/belt/compliance,0.5,0.2,0.1")}, analytic_model()); }),
                  "lower bound 0.5 must be below the upper bound 0.2");
}

// A selection key as a candidate (a switch): the options are the model's, the baseline is the
// base case's option, the choices are option numbers; bounds and steps are not the way to
// declare it, and wrong declarations say so.
const char* const switch_catalogue = R"(subsection Candidate effects
  set names = round
  subsection round
    set description = tubers as spheres
    set keys        = Analytic model/tuber shape
    set choices     = sphere
  end
end
)";

TEST(ValidationCatalogueFile, SelectionKeyIsASwitchWithTheModelsOptions)
{
  const std::string path = write_file("switch_catalogue.prm", switch_catalogue);
  const EffectCatalogue c = resolve(read_catalogue_file(path), analytic_model());
  ASSERT_EQ(c.size(), 1u);
  ASSERT_TRUE(c[0].is_switch());
  const EffectParameter& p = c[0].parameters[0];
  EXPECT_EQ(p.options, (std::vector<std::string>{"clump", "sphere"}));
  EXPECT_EQ(p.baseline, 0.0) << "analytic.prm leaves the shape at its default, clump";
  EXPECT_EQ(p.alternatives, std::vector<double>{1.0});
  EXPECT_EQ(p.value_text(1), "sphere");
  EXPECT_NO_THROW(check_catalogue(c));
  // the same from the command line
  const EffectCatalogue d =
      resolve({parse_candidate("round,Analytic model/tuber shape,sphere")}, analytic_model());
  EXPECT_EQ(d[0].parameters[0].alternatives, std::vector<double>{1.0});

  auto variant = [](const std::string& from, const std::string& to)
  {
    std::string text = switch_catalogue;
    text.replace(text.find(from), from.size(), to);
    const std::string file = write_file("switch_variant.prm", text);
    return input_error([&] { check_catalogue(resolve(read_catalogue_file(file), analytic_model())); });
  };
  expect_contains(variant("set choices     = sphere", "set choices = sphere\n    set lower bounds = 0"),
                  "Candidate effects/round/lower bounds is set together with choices");
  // several keys switch together, one option each
  expect_contains(variant("Analytic model/tuber shape", "Analytic model/tuber shape, Walls/belt/compliance"),
                  "choices = sphere: 1 choices for 2 keys");
  expect_contains(variant("Analytic model/tuber shape\n    set choices     = sphere",
                          "Analytic model/tuber shape, Walls/belt/compliance\n    set choices = sphere, 1"),
                  "key 'Walls/belt/compliance': choices are given, but the model's key is not a selection");
  expect_contains(variant("= sphere", "= cube"),
                  "'cube': not an option of this selection key (clump|sphere)");
  expect_contains(variant("= sphere", "= clump"),
                  "choice 'clump' must be an option other than the baseline's 'clump'");
  expect_contains(variant("Analytic model/tuber shape", "Walls/belt/compliance"),
                  "choices are given, but the model's key is not a selection");
  expect_contains(variant("    set choices     = sphere\n", ""),
                  "Candidate effects/round/lower bounds is not set");
}
