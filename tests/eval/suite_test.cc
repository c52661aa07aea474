// Suite files: what a good file gives (defaults, includes, paths relative to the file), and the
// specific error each kind of mistake gives (file, line, key). Also: every suite shipped in
// config/eval/ loads.
#include "etde/eval/suite.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "etde/io/errors.h"

namespace etde::eval {
namespace {

namespace fs = std::filesystem;

class SuiteFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("etde_suite_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scen");
    Write("scen/a.yaml", "name: a\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  // The ConfigError message LoadSuite gives for `text`, or "" when it loads.
  std::string ErrorOf(const std::string& text) {
    const fs::path p = Write("s.yaml", text);
    try {
      LoadSuite(p);
    } catch (const io::ConfigError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(SuiteFiles, ReadsCasesWithDefaultsAndIncludes) {
  Write("inc.yaml",
        "name: included\n"
        "defaults: {seeds: [5, 6], params: ['point_skip=4']}\n"
        "cases:\n"
        "  - {name: inc1, scenario: scen/a.yaml}\n");
  const fs::path top = Write("top.yaml",
                             "name: top\n"
                             "description: the top suite\n"
                             "targets: true\n"
                             "horizon_margin_m: 0.3\n"
                             "persistence_frames: 3\n"
                             "include: [inc.yaml]\n"
                             "defaults: {rate_hz: 20}\n"
                             "cases:\n"
                             "  - name: c1\n"
                             "    scenario: scen/a.yaml\n"
                             "    set: ['trajectory.roll_deg=90', 'segments.1.direction_deg=30']\n"
                             "    params: ['detection.min_inner_annuli=3']\n"
                             "    seeds: 9\n"
                             "    from_m: 2\n"
                             "    to_m: 10.5\n"
                             "  - {name: c2, scenario: scen/a.yaml, rate_hz: 30}\n");
  const Suite s = LoadSuite(top);
  EXPECT_EQ(s.name, "top");
  EXPECT_EQ(s.description, "the top suite");
  EXPECT_TRUE(s.check_targets);
  EXPECT_DOUBLE_EQ(s.horizon_margin_m, 0.3);
  EXPECT_EQ(s.persistence_frames, 3);
  ASSERT_EQ(s.cases.size(), 3u);
  // Included cases come first, in the order the file lists them.
  EXPECT_EQ(s.cases[0].name, "inc1");
  EXPECT_EQ(s.cases[0].group, "included");
  EXPECT_EQ(s.cases[0].seeds, (std::vector<std::uint64_t>{5, 6}));
  EXPECT_EQ(s.cases[0].params_set, (std::vector<std::string>{"point_skip=4"}));
  EXPECT_FALSE(s.cases[0].rate_hz);  // the includer's defaults do not reach included cases
  EXPECT_TRUE(fs::equivalent(s.cases[0].scenario, dir_ / "scen/a.yaml"));
  const EvalCase& c1 = s.cases[1];
  EXPECT_EQ(c1.group, "top");
  EXPECT_EQ(c1.scenario_set,
            (std::vector<std::string>{"trajectory.roll_deg=90", "segments.1.direction_deg=30"}));
  EXPECT_EQ(c1.params_set, (std::vector<std::string>{"detection.min_inner_annuli=3"}));
  EXPECT_EQ(c1.seeds, (std::vector<std::uint64_t>{9}));
  EXPECT_DOUBLE_EQ(*c1.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(*c1.from_m, 2.0);
  EXPECT_DOUBLE_EQ(*c1.to_m, 10.5);
  EXPECT_DOUBLE_EQ(*s.cases[2].rate_hz, 30.0);
  EXPECT_EQ(s.cases[2].seeds, (std::vector<std::uint64_t>{1}));
  EXPECT_FALSE(s.cases[2].from_m);
}

TEST_F(SuiteFiles, EachMistakeGetsItsOwnMessage) {
  auto expect_error = [&](const std::string& text, std::initializer_list<const char*> parts) {
    const std::string message = ErrorOf(text);
    ASSERT_FALSE(message.empty()) << "no error for:\n" << text;
    for (const char* part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
  };
  expect_error("cases:\n  - {name: x, scenario: scen/a.yaml, seed: 3}\n",
               {"s.yaml:2", "cases[0].seed", "unknown key"});
  expect_error("cases:\n  - {name: x, scenario: scen/missing.yaml}\n",
               {"s.yaml:2", "cases[0].scenario", "not found"});
  expect_error("cases:\n  - {name: x}\n", {"cases[0].scenario", "needs a scenario"});
  expect_error("cases:\n  - {scenario: scen/a.yaml}\n", {"cases[0].name", "needs a name"});
  expect_error(
      "cases:\n  - {name: x, scenario: scen/a.yaml}\n  - {name: x, scenario: scen/a.yaml}\n",
      {"s.yaml:3", "duplicate case name 'x'"});
  expect_error("cases:\n  - {name: x, scenario: scen/a.yaml, seeds: [1, -2]}\n",
               {"cases[0].seeds[1]", "non-negative integer"});
  expect_error("cases:\n  - {name: x, scenario: scen/a.yaml, seeds: []}\n", {"empty"});
  expect_error("cases:\n  - {name: x, scenario: scen/a.yaml, rate_hz: fast}\n",
               {"cases[0].rate_hz", "expected a number"});
  expect_error("cases:\n  - {name: x, scenario: scen/a.yaml, from_m: 5, to_m: 4}\n",
               {"cases[0].to_m", "greater than from_m"});
  expect_error("cases:\n  - {name: x, scenario: scen/a.yaml, set: 'a=1'}\n",
               {"cases[0].set", "list of strings"});
  expect_error("horizon_margin_m: 9\ncases:\n  - {name: x, scenario: scen/a.yaml}\n",
               {"s.yaml:1", "horizon_margin_m", "out of range"});
  expect_error("cases: {name: x}\n", {"expected a list of cases"});
  expect_error("name: empty\n", {"no cases"});
  expect_error("cases: [\n", {"not valid YAML"});
  expect_error("include: [nowhere.yaml]\n", {"nowhere.yaml", "not found", "included from"});
  // A cycle: s.yaml includes loop.yaml, which includes s.yaml.
  Write("loop.yaml", "include: [s.yaml]\n");
  expect_error("include: [loop.yaml]\n", {"include cycle"});
}

TEST_F(SuiteFiles, ResolvesNamesInTheSuiteFolder) {
  const fs::path given = Write("mine.yaml", "cases: []\n");
  EXPECT_EQ(ResolveSuitePath(given.string()), given);
  EXPECT_EQ(ResolveSuitePath("default"), SuiteDir() / "default.yaml");
  try {
    ResolveSuitePath("no_such_suite");
    FAIL() << "no error";
  } catch (const io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_suite.yaml"), std::string::npos) << e.what();
  }
}

// Every suite shipped in config/eval/ loads, its cases name existing scenarios, and the
// `default` suite asks for the targets.
TEST(ShippedSuites, AllLoad) {
  int suites = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(ETDE_SOURCE_DIR) / "config/eval")) {
    if (entry.path().extension() != ".yaml") continue;
    ++suites;
    SCOPED_TRACE(entry.path().string());
    Suite s;
    ASSERT_NO_THROW(s = LoadSuite(entry.path()));
    EXPECT_FALSE(s.cases.empty());
    for (const EvalCase& c : s.cases) EXPECT_TRUE(fs::exists(c.scenario)) << c.name;
  }
  EXPECT_GE(suites, 10);
  EXPECT_TRUE(LoadSuite(fs::path(ETDE_SOURCE_DIR) / "config/eval/default.yaml").check_targets);
}

}  // namespace
}  // namespace etde::eval
