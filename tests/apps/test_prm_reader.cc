// The .prm reader: deal.II syntax (subsections, continuation lines, comments), patterns with
// deal.II's descriptions, unknown keys and pattern mismatches reported with file and line.
#include "util/input_error.h"
#include "util/prm_reader.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace tuberflow;
using namespace tuberflow::prm;

namespace
{
std::string write(const std::string& name, const std::string& text)
{
  const std::string f = "/tmp/tuberflow_prm_test_" + name + ".prm";
  std::ofstream(f) << text;
  return f;
}

void declare(ParameterHandler& p)
{
  p.enter_subsection("Outer section");
  p.declare_entry("a value", "1.5", Patterns::Double(0, 10), "a number [m]");
  p.declare_entry("count", "3", Patterns::Integer(0), "a count");
  p.declare_entry("flag", "false", Patterns::Bool(), "a flag");
  p.declare_entry("kind", "x", Patterns::Selection("x|y z|w"), "a choice");
  p.declare_entry("vector", "0, 0, 0", Patterns::List(Patterns::Double(), 3, 3), "three numbers");
  p.enter_subsection("inner");
  p.declare_entry("text", "", Patterns::Anything(), "free text");
  p.leave_subsection();
  p.leave_subsection();
}
} // namespace

TEST(UnitPrmReader, ReadsDealIiSyntax)
{
  ParameterHandler p;
  declare(p);
  p.parse_input(write("ok", "# comment\nsubsection Outer   section\n  set a value = 2.5  # trailing\n"
                            "  set count=7\n  set flag = true\n  set kind = y z\n"
                            "  set vector = 1, \\\n   2, 3\n  subsection inner\n    set text = hello world\n"
                            "  end\nend\n"));
  p.enter_subsection("Outer section");
  EXPECT_EQ(p.get_double("a value"), 2.5);
  EXPECT_EQ(p.get_integer("count"), 7);
  EXPECT_TRUE(p.get_bool("flag"));
  EXPECT_EQ(p.get("kind"), "y z");
  EXPECT_EQ(split_string_list(p.get("vector")), (std::vector<std::string>{"1", "2", "3"}));
  p.enter_subsection("inner");
  EXPECT_EQ(p.get("text"), "hello world");
}

TEST(UnitPrmReader, ReportsUnknownKeysAndPatternMismatchesWithTheLine)
{
  ParameterHandler p;
  declare(p);
  try
  {
    p.parse_input(write("bad1", "subsection Outer section\n\n  set a valeu = 1\nend\n"));
    FAIL();
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("Line <3>"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No entry with name <a valeu>"), std::string::npos);
  }
  try
  {
    p.parse_input(write("bad2", "subsection Outer section\n  set a value = 11\nend\n"));
    FAIL();
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("[Double 0...10 (inclusive)]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(p.parse_input(write("bad3", "subsection Outer section\n  set vector = 1, 2\nend\n")), InputError);
  EXPECT_THROW(p.parse_input(write("bad4", "subsection Outer section\n  set kind = q\nend\n")), InputError);
  EXPECT_THROW(p.parse_input(write("bad5", "subsection Nowhere\nend\n")), InputError);
  EXPECT_THROW(p.parse_input(write("bad6", "subsection Outer section\n")), InputError) << "unclosed";
  EXPECT_NO_THROW(p.parse_input(write("skip", "subsection Nowhere\n set x = 1\nend\n"), "", true));
}

TEST(UnitPrmReader, SetValidatesAndPrintDocumentsEveryKey)
{
  ParameterHandler p;
  declare(p);
  p.enter_subsection("Outer section");
  EXPECT_THROW(p.set("count", "-1"), InputError);
  EXPECT_THROW(p.set("nothing", "1"), InputError);
  p.set("count", "12");
  EXPECT_EQ(p.get_integer("count"), 12);
  p.leave_subsection();
  std::ostringstream out;
  p.print_parameters(out);
  EXPECT_NE(out.str().find("# a number [m]"), std::string::npos);
  EXPECT_NE(out.str().find("set count = 12"), std::string::npos);
}

TEST(UnitPrmReader, IncludeReadsAFileRelativeToTheIncludingOneInTheCurrentSubsection)
{
  ParameterHandler p;
  declare(p);
  std::ofstream("/tmp/tuberflow_prm_test_inc_part.prm") << "set count = 11\nsubsection inner\nset text = from include\nend\n";
  // The including file sets `a value` after the include, so later lines win as in deal.II.
  p.parse_input(write("inc_main", "subsection Outer section\n  set a value = 4\n  include tuberflow_prm_test_inc_part.prm\n"
                                  "  set flag = true\nend\n"));
  p.enter_subsection("Outer section");
  EXPECT_EQ(p.get_integer("count"), 11);
  EXPECT_EQ(p.get_double("a value"), 4);
  EXPECT_TRUE(p.get_bool("flag"));
  p.enter_subsection("inner");
  EXPECT_EQ(p.get("text"), "from include");
  ParameterHandler q;
  declare(q);
  try
  {
    q.parse_input(write("inc_missing", "include no_such_file.prm\n"));
    FAIL() << "a missing include must be an error";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("Line <1>"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no_such_file.prm"), std::string::npos) << e.what();
  }
}
