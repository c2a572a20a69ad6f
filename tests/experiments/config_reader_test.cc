#include "config_reader.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace nbv::experiments::internal {
namespace {

// Expects `f` to throw std::runtime_error whose message contains every fragment.
template <typename F>
void ExpectErrorMentions(F f, std::initializer_list<const char*> fragments) {
  try {
    f();
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    for (const char* s : fragments) {
      EXPECT_NE(std::string(e.what()).find(s), std::string::npos)
          << "'" << s << "' missing from: " << e.what();
    }
  }
}

TEST(ConfigReader, ReadsTypedValuesAndDefaults) {
  ConfigReader r("cfg.yaml", YAML::Load("a: 2.5\nb: 7\nc: true\nd: hello\n"));
  EXPECT_DOUBLE_EQ(r.Number("a", 0, 10), 2.5);
  EXPECT_EQ(r.Integer("b", 0, 10), 7);
  EXPECT_TRUE(r.Bool("c", false));
  EXPECT_EQ(r.String("d"), "hello");
  EXPECT_DOUBLE_EQ(r.Number("missing", 4.0, 0, 10), 4.0);
  EXPECT_NO_THROW(r.Finish());
}

TEST(ConfigReader, UnknownKeyIsNamedWithItsLine) {
  ConfigReader r("cfg.yaml", YAML::Load("seed: 1\nplaner: x\n"));
  r.Seed("seed", 0);
  ExpectErrorMentions([&] { r.Finish(); }, {"cfg.yaml:2", "unknown key 'planer'", "seed"});
}

TEST(ConfigReader, UnknownKeyInSectionIsQualified) {
  ConfigReader root("cfg.yaml", YAML::Load("planner:\n  particles: 10\n  partcles: 3\n"));
  ConfigReader planner = root.Sub("planner");
  planner.Integer("particles", 1, 1, 100000);
  ExpectErrorMentions([&] { planner.Finish(); }, {"cfg.yaml:3", "planner.partcles"});
}

TEST(ConfigReader, WrongTypeNamesKeyValueAndType) {
  ConfigReader r("cfg.yaml", YAML::Load("x: 1\nparticles: many\n"));
  ExpectErrorMentions([&] { r.Integer("particles", 1, 1, 10); },
                      {"cfg.yaml:2", "particles", "'many'", "integer"});
}

TEST(ConfigReader, OutOfRangeNamesTheRange) {
  ConfigReader r("cfg.yaml", YAML::Load("samples: 0\n"));
  ExpectErrorMentions([&] { r.Integer("samples", 1, 1, 100000); },
                      {"samples", "0", "[1, 100000]"});
}

TEST(ConfigReader, ChoiceListsAllowedValues) {
  ConfigReader r("cfg.yaml", YAML::Load("kind: clever\n"));
  ExpectErrorMentions([&] { r.Choice("kind", "random", {"random", "greedy"}); },
                      {"'clever'", "random, greedy"});
}

TEST(ConfigReader, MissingRequiredKeyIsNamed) {
  ConfigReader r("cfg.yaml", YAML::Load("a: 1\n"));
  ExpectErrorMentions([&] { r.String("models"); }, {"missing required key 'models'"});
}

TEST(ConfigReader, RelativePathsResolveAgainstTheConfigFolder) {
  ConfigReader r("/data/exp/cfg.yaml", YAML::Load("models: ../m/set.yaml\n"));
  EXPECT_EQ(r.Path("models"), "/data/m/set.yaml");
}

TEST(ConfigReader, NegativeSeedIsRejected) {
  ConfigReader r("cfg.yaml", YAML::Load("seed: -3\n"));
  ExpectErrorMentions([&] { r.Seed("seed", 0); }, {"seed", "non-negative"});
}

TEST(ApplyOverride, SetsNestedValuesKeepingTypes) {
  YAML::Node root = YAML::Load("planner:\n  particles: 500\nseed: 1\n");
  ApplyOverride(root, "planner.particles=50");
  ApplyOverride(root, "seed=9");
  ApplyOverride(root, "sim.operator.policy=static");
  EXPECT_EQ(root["planner"]["particles"].as<int>(), 50);
  EXPECT_EQ(root["seed"].as<int>(), 9);
  EXPECT_EQ(root["sim"]["operator"]["policy"].as<std::string>(), "static");
}

TEST(ApplyOverride, MalformedAssignmentIsRejected) {
  YAML::Node root = YAML::Load("seed: 1\n");
  EXPECT_THROW(ApplyOverride(root, "seed"), std::runtime_error);
  EXPECT_THROW(ApplyOverride(root, "=3"), std::runtime_error);
  ExpectErrorMentions([&] { ApplyOverride(root, "seed.x=3"); }, {"seed", "not a section"});
}

// `particles: ~` and `particles:` used to read as absent, i.e. the default.
TEST(ConfigReader, KeyWithoutAValueIsAnErrorNamingFileLineAndKey) {
  for (const char* text : {"seed: 1\nparticles: ~\n", "seed: 1\nparticles:\n"}) {
    ConfigReader r("cfg.yaml", YAML::Load(text));
    ExpectErrorMentions([&] { r.Integer("particles", 500, 1, 100000); },
                        {"cfg.yaml:2", "key 'particles'", "has no value"});
  }
  ConfigReader r("cfg.yaml", YAML::Load("a: ~\nb: ~\nc: ~\nd: ~\ne: ~\nf: ~\ng: ~\n"));
  ExpectErrorMentions([&] { r.Number("a", 1.0, 0, 10); }, {"cfg.yaml:1", "'a'", "no value"});
  ExpectErrorMentions([&] { r.Bool("b", true); }, {"cfg.yaml:2", "'b'", "no value"});
  ExpectErrorMentions([&] { r.Seed("c", 1); }, {"cfg.yaml:3", "'c'", "no value"});
  ExpectErrorMentions([&] { r.String("d", "x"); }, {"cfg.yaml:4", "'d'", "no value"});
  ExpectErrorMentions([&] { r.Numbers("e", 0, 1); }, {"cfg.yaml:5", "'e'", "no value"});
  ExpectErrorMentions([&] { r.Choices("f", {"x"}, {}); }, {"cfg.yaml:6", "'f'", "no value"});
  ExpectErrorMentions([&] { r.Vector3("g", Eigen::Vector3d::Zero()); },
                      {"cfg.yaml:7", "'g'", "no value"});
}

// A resolved config writes "~" for a path that is not set; it must read back.
TEST(ConfigReader, NullPathAndNullSectionStayAllowed) {
  ConfigReader r("cfg.yaml", YAML::Load("dir: ~\nsection: ~\n"));
  EXPECT_EQ(r.Path("dir", ""), "");
  ConfigReader section = r.Sub("section");
  EXPECT_EQ(section.Integer("n", 3, 0, 10), 3);
  EXPECT_NO_THROW(r.Finish());
}

// yaml-cpp keeps both entries of a repeated key and reads the first.
TEST(ConfigReader, RepeatedKeyIsAnErrorNamingBothLines) {
  ExpectErrorMentions([] { ConfigReader("cfg.yaml", YAML::Load("seed: 1\nx: 2\nseed: 3\n")); },
                      {"cfg.yaml:3", "key 'seed' is given twice", "first on line 1"});
  ConfigReader root("cfg.yaml", YAML::Load("planner:\n  particles: 10\n  particles: 20\n"));
  ExpectErrorMentions([&] { root.Sub("planner"); },
                      {"cfg.yaml:3", "key 'planner.particles' is given twice", "first on line 2"});
}

TEST(ApplyOverride, EmptyValueIsAnErrorNotTheDefault) {
  YAML::Node root = YAML::Load("planner:\n  particles: 500\n");
  ExpectErrorMentions([&] { ApplyOverride(root, "planner.particles="); },
                      {"--set 'planner.particles='", "no value after '='"});
  ExpectErrorMentions([&] { ApplyOverride(root, "planner.particles=  "); }, {"no value"});
}

}  // namespace
}  // namespace nbv::experiments::internal
