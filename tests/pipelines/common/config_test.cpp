#include "pipelines/common/config.hpp"

#include <gtest/gtest.h>

namespace pipelines {
namespace {

TEST(Config, NumbersAreSiAndStringsCarryUnits) {
  const Config c = Config::parse("a = 0.004\nb = \"4 mm\"\nc = \"15 GPa\"\n", "t.toml");
  EXPECT_DOUBLE_EQ(c.number("a", Unit::kLength), 0.004);
  EXPECT_DOUBLE_EQ(c.number("b", Unit::kLength), 0.004);
  EXPECT_DOUBLE_EQ(c.number("c", Unit::kPressure), 15e9);
}

TEST(Config, AUnitOfTheWrongKindIsRefusedNamingFileKeyAndValue) {
  const Config c = Config::parse("[s]\nradius = \"4 kg\"\n", "t.toml");
  try {
    c.number("s.radius", Unit::kLength);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("t.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("s.radius"), std::string::npos) << m;
    EXPECT_NE(m.find("4 kg"), std::string::npos) << m;
    EXPECT_NE(m.find("mass"), std::string::npos) << m;
  }
  const Config d = Config::parse("x = \"4 furlongs\"\n", "t.toml");
  EXPECT_THROW(d.number("x", Unit::kLength), ConfigError);
}

TEST(Config, UnknownKeysAreRefused) {
  const Config c = Config::parse("[m]\nfriction = 0.4\nfrcition = 0.5\n", "t.toml");
  c.number("m.friction", Unit::kNone);
  try {
    c.check_unused();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.frcition"), std::string::npos) << e.what();
  }
}

TEST(Config, MissingKeyAndWrongTypeNameTheKey) {
  const Config c = Config::parse("n = \"abc\"\nflag = 3\n", "t.toml");
  EXPECT_THROW(c.number("missing", Unit::kNone), ConfigError);
  EXPECT_THROW(c.number("n", Unit::kNone), ConfigError);
  EXPECT_THROW(c.boolean_or("flag", false), ConfigError);
}

TEST(Config, OverridesReplaceAndAddKeysIncludingArrayElements) {
  const Config c =
      Config::parse("[walls.platen]\nvelocity = [0, 0, -0.01]\n[[spheres]]\nradius = 1\n", "t.toml",
                    {"walls.platen.velocity=[0,0,-0.05]", "spheres.0.radius=\"2 mm\"",
                     "simulation.duration=0.5", "name=word"});
  EXPECT_DOUBLE_EQ(c.vec3("walls.platen.velocity", Unit::kVelocity)[2], -0.05);
  EXPECT_DOUBLE_EQ(c.number("spheres.0.radius", Unit::kLength), 0.002);
  EXPECT_DOUBLE_EQ(c.number("simulation.duration", Unit::kTime), 0.5);
  EXPECT_EQ(c.string("name"), "word");
  EXPECT_THROW(Config::parse("", "t.toml", {"novalue"}), ConfigError);
}

// An error in a value given with --set names the override, not the file (issue 17 item 5).
TEST(Config, OverrideErrorsNameTheOverrideNotTheFile) {
  auto message = [](const std::vector<std::string>& ov, auto&& read) {
    const Config c = Config::parse("[a]\nx = 1\n[t]\ny = 2\n", "t.toml", ov);
    try {
      read(c);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // A wrong unit, a value a caller refuses, a misspelt key, a value in an overridden table.
  std::string m = message({"a.x=\"1 kg\""}, [](const Config& c) { c.number("a.x", Unit::kTime); });
  EXPECT_EQ(m.rfind("--set 'a.x=\"1 kg\"': key 'a.x'", 0), 0u) << m;
  EXPECT_EQ(m.find("t.toml"), std::string::npos) << m;
  m = message({"a.x=-3"}, [](const Config& c) { c.fail("a.x", "must be > 0"); });
  EXPECT_EQ(m, "--set 'a.x=-3': key 'a.x' = -3: must be > 0");
  m = message({"a.xx=1"}, [](const Config& c) {
    c.number("a.x", Unit::kNone);
    c.number("t.y", Unit::kNone);
    c.check_unused();
  });
  EXPECT_EQ(m.rfind("--set 'a.xx=1': unknown key 'a.xx'", 0), 0u) << m;
  m = message({"t={y = \"2 m\"}"}, [](const Config& c) { c.number("t.y", Unit::kTime); });
  EXPECT_EQ(m.rfind("--set 't={y = \"2 m\"}': key 't.y'", 0), 0u) << m;
  // A key the override did not touch is still the file's.
  m = message({"a.x=1"}, [](const Config& c) { c.fail("t.y", "bad"); });
  EXPECT_EQ(m, "t.toml: key 't.y' = 2: bad");
}

TEST(Config, SourceOfATableNamesOverridesOfItItsParentsAndKeysInsideIt) {
  const std::string text = "[a]\nx = 1\n[a.b]\ny = 2\n[ab]\nz = 3\n";
  auto source = [&](const std::vector<std::string>& ov, const char* table) {
    return Config::parse(text, "t.toml", ov).source_of_table(table);
  };
  EXPECT_EQ(source({}, "a"), "t.toml");
  EXPECT_EQ(source({"a.x=5"}, "a"), "--set 'a.x=5'");            // a key inside
  EXPECT_EQ(source({"a.b.y=5"}, "a"), "--set 'a.b.y=5'");        // deeper inside
  EXPECT_EQ(source({"a={x = 2}"}, "a.b"), "--set 'a={x = 2}'");  // a table above
  EXPECT_EQ(source({"a.x=5", "a.b.y=6"}, "a"), "--set 'a.b.y=6', --set 'a.x=5'");
  EXPECT_EQ(source({"ab.z=5"}, "a"), "t.toml");   // a sibling whose name starts alike
  EXPECT_EQ(source({"a.x=5"}, "a.b"), "t.toml");  // beside the table, not in it
}

TEST(Config, SyntaxErrorsGiveFileAndLine) {
  try {
    Config::parse("a = 1\nb = = 2\n", "bad.toml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pipelines
