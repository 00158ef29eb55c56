// .prm fragments of calibrated overrides and the minimal .prm value reader.
#include "util/input_error.h"
#include "validate/prm_fragment.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

using namespace tuberflow;
using namespace tuberflow::validate;
using namespace tuberflow::validate::test;

TEST(UnitPrmFragment, NestsAndMergesSubsections)
{
  const std::string text = prm_fragment({{"Interactions/potato-steel/rolling friction", 0.055},
                                         {"Materials/potato/mass spread", 0.25},
                                         {"Interactions/potato-steel/restitution", 0.6},
                                         {"Interactions/potato-potato/friction", 0.5},
                                         {"top level", 3}},
                                        {"calibrated"});
  EXPECT_EQ(text, "# calibrated\n"
                  "set top level = 3\n"
                  "subsection Interactions\n"
                  "  subsection potato-steel\n"
                  "    set rolling friction = 0.055\n"
                  "    set restitution = 0.6\n"
                  "  end\n"
                  "  subsection potato-potato\n"
                  "    set friction = 0.5\n"
                  "  end\n"
                  "end\n"
                  "subsection Materials\n"
                  "  subsection potato\n"
                  "    set mass spread = 0.25\n"
                  "  end\n"
                  "end\n");
  EXPECT_THROW(prm_fragment({{"A//b", 1}}), InputError);
  EXPECT_THROW(prm_fragment({{"A/b=c", 1}}), InputError);
}

TEST(UnitPrmFragment, WrittenFragmentReadsBack)
{
  const Overrides o = {{"Interactions/potato-steel/rolling friction", 0.05797309297442472},
                       {"Walls/belt/compliance", 0.4}};
  const std::string path = work_dir + "/fragment.prm";
  write_prm_fragment(path, o, {"test"});
  const auto values = read_prm_values(path);
  ASSERT_EQ(values.size(), 2u);
  EXPECT_EQ(std::stod(values.at("Interactions/potato-steel/rolling friction")),
            0.05797309297442472);
  EXPECT_EQ(values.at("Walls/belt/compliance"), "0.4");
}

TEST(UnitPrmFragment, ReaderErrorsNameTheLine)
{
  const std::string p =
      write_file("unbalanced.prm", "subsection A\n  set x = 1 # comment\nend\nend\n");
  try
  {
    read_prm_values(p);
    ADD_FAILURE();
  }
  catch (const InputError& e)
  {
    EXPECT_EQ(std::string(e.what()).rfind(p + ":4: 'end' without", 0), 0u) << e.what();
  }
  EXPECT_THROW(read_prm_values(write_file("open.prm", "subsection A\n")), InputError);
  EXPECT_THROW(read_prm_values(write_file("junk.prm", "hello\n")), InputError);
  const auto v =
      read_prm_values(write_file("cont.prm", "subsection A\n  set long = 1, \\\n 2\nend\n"));
  EXPECT_EQ(v.at("A/long"), "1,  2");
}

TEST(UnitPrmFragment, ParseOverride)
{
  const Override o = parse_override("Interactions/potato-steel/rolling friction = 0.05");
  EXPECT_EQ(o.first, "Interactions/potato-steel/rolling friction");
  EXPECT_EQ(o.second, 0.05);
  EXPECT_THROW(parse_override("no equals"), InputError);
  EXPECT_THROW(parse_override("A/b=fast"), InputError);
  EXPECT_THROW(parse_override("/b=1"), InputError);
}
