// Configuration loading: config/etde.yaml equals the struct defaults (Table 4, §6.1), DumpParams
// round-trips, and each kind of bad value gives its own message with file, line and key.
#include "etde/io/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "etde/io/recording.h"

namespace etde::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Every field as (dotted key, value) — choices as their index, flags as 0/1, angles in radians.
class Flatten : public ParamVisitor {
 public:
  std::map<std::string, double> values;
  void BeginSection(std::string_view name) override { prefix_.push_back(std::string(name) + "."); }
  void EndSection() override { prefix_.pop_back(); }
  void Real(std::string_view k, double& v, double, double, std::string_view,
            std::string_view) override {
    Put(k, v);
  }
  void AngleDeg(std::string_view k, double& v, double, double, std::string_view) override {
    Put(k, v);
  }
  void Integer(std::string_view k, int& v, int, int, std::string_view) override { Put(k, v); }
  void Flag(std::string_view k, bool& v, std::string_view) override { Put(k, v ? 1 : 0); }
  void Choice(std::string_view k, int& v, std::span<const std::string_view>,
              std::string_view) override {
    Put(k, v);
  }

 private:
  void Put(std::string_view key, double value) {
    std::string path;
    for (const std::string& p : prefix_) path += p;
    values[path + std::string(key)] = value;
  }
  std::vector<std::string> prefix_;
};

// "(allowed: MIN..MAX[ unit])" of one key as params.cc declares it, so these tests follow edits
// of the ranges there while still checking the loader reports the declared range.
class RangeOf : public ParamVisitor {
 public:
  explicit RangeOf(std::string key) : key_(std::move(key)) {}
  std::string text;
  void BeginSection(std::string_view name) override { prefix_ = std::string(name) + "."; }
  void EndSection() override { prefix_.clear(); }
  void Real(std::string_view k, double&, double min, double max, std::string_view unit,
            std::string_view) override {
    Put(k, Num(min) + ".." + Num(max) + (unit.empty() ? "" : " ") + std::string(unit));
  }
  void AngleDeg(std::string_view k, double&, double min, double max, std::string_view) override {
    Put(k, Num(min) + ".." + Num(max) + " deg");
  }
  void Integer(std::string_view k, int&, int min, int max, std::string_view) override {
    Put(k, std::to_string(min) + ".." + std::to_string(max));
  }
  void Flag(std::string_view, bool&, std::string_view) override {}
  void Choice(std::string_view, int&, std::span<const std::string_view>,
              std::string_view) override {}

 private:
  static std::string Num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  void Put(std::string_view k, const std::string& range) {
    if (prefix_ + std::string(k) == key_) text = "(allowed: " + range + ")";
  }
  std::string key_;
  std::string prefix_;
};

std::string Allowed(const std::string& key) {
  Params p;
  RangeOf range(key);
  VisitParams(p, range);
  EXPECT_FALSE(range.text.empty()) << key;
  return range.text;
}

std::map<std::string, double> Values(Params p) {
  Flatten flatten;
  VisitParams(p, flatten);
  return flatten.values;
}

// Moves every field to another value inside its range (a different one from the default).
class Perturb : public ParamVisitor {
 public:
  void BeginSection(std::string_view) override {}
  void EndSection() override {}
  void Real(std::string_view, double& v, double min, double max, std::string_view,
            std::string_view) override {
    v = min + (max - min) * 0.3141592653589793;
  }
  void AngleDeg(std::string_view, double& v, double min, double max, std::string_view) override {
    v = DegToRad(min + (max - min) * 0.2718281828);
  }
  void Integer(std::string_view, int& v, int min, int max, std::string_view) override {
    v = v == min ? max : min;
  }
  void Flag(std::string_view, bool& v, std::string_view) override { v = !v; }
  void Choice(std::string_view, int& v, std::span<const std::string_view> names,
              std::string_view) override {
    v = (v + 1) % static_cast<int>(names.size());
  }
};

class ConfigFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("etde_config_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& text, const std::string& name = "test.yaml") {
    const fs::path file = dir_ / name;
    std::ofstream(file) << text;
    return file;
  }
  // The message of the ConfigError LoadParams throws (fails the test when none is thrown).
  std::string LoadError(const std::string& text, std::vector<std::string> overrides = {}) {
    const fs::path file = Write(text);
    try {
      LoadParams(file, overrides);
    } catch (const ConfigError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no ConfigError for:\n" << text;
    return {};
  }
  fs::path dir_;
};

const fs::path kDefaultFile = fs::path(ETDE_SOURCE_DIR) / "config" / "etde.yaml";

TEST(DefaultConfig, FileEqualsTheStructDefaults) {
  const Params loaded = LoadParams(kDefaultFile);
  EXPECT_EQ(Values(loaded), Values(Params{}))
      << "config/etde.yaml differs from the defaults in params.h; regenerate it with\n"
         "  build/bin/etde-config --defaults > config/etde.yaml";
}

TEST(DefaultConfig, FileNamesEveryKey) {
  // A key missing from the file would silently take the struct default; require all of them.
  const YAML::Node root = YAML::LoadFile(kDefaultFile.string());
  for (const auto& [key, value] : Values(Params{})) {
    YAML::Node node = root;
    std::size_t start = 0;
    bool found = true;
    while (found) {
      const std::size_t dot = key.find('.', start);
      const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
      const YAML::Node child = static_cast<const YAML::Node&>(node)[part];
      found = child.IsDefined();
      if (found) node.reset(child);
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    EXPECT_TRUE(found && node.IsScalar())
        << "config/etde.yaml lacks " << key
        << "; regenerate it with build/bin/etde-config --defaults > config/etde.yaml";
  }
}

TEST(DefaultConfig, TableFourValues) {
  // The paper's Table 4 and §6.1, independently of the struct (so the struct cannot drift).
  const Params p = LoadParams(kDefaultFile);
  EXPECT_DOUBLE_EQ(p.elbow.pipe_radius_m, 0.2421);
  EXPECT_EQ(p.pose.num_points, 64);
  EXPECT_DOUBLE_EQ(p.pose.band_thickness_m, 0.05);
  EXPECT_DOUBLE_EQ(p.detection.annulus_width_m, 0.02);
  EXPECT_DOUBLE_EQ(p.elbow.xband_width_m, 0.10);
  EXPECT_DOUBLE_EQ(p.elbow.plane_distance_m, 0.05);
  EXPECT_NEAR(RadToDeg(p.tee.cband_width), 5.0, 1e-12);
  EXPECT_EQ(p.point_skip, 8);
  EXPECT_DOUBLE_EQ(p.bands.pose_near_m, 0.5);
  EXPECT_DOUBLE_EQ(p.bands.pose_far_m, 1.2);
  EXPECT_DOUBLE_EQ(p.bands.etde_near_m, 1.2);
  EXPECT_DOUBLE_EQ(p.bands.etde_far_m, 2.0);
  EXPECT_EQ(p.camera.width, 640);
  EXPECT_EQ(p.camera.height, 480);
  EXPECT_NEAR(RadToDeg(p.camera.hfov), 69.0, 1e-12);
  EXPECT_NEAR(RadToDeg(p.camera.vfov), 51.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.camera.rate_hz, 10.0);
}

TEST_F(ConfigFileTest, DumpOfDefaultsLoadsBackExactly) {
  EXPECT_EQ(Values(LoadParams(Write(DumpParams(Params{})))), Values(Params{}));
}

TEST_F(ConfigFileTest, DumpOfEveryFieldChangedReadsBackExactly) {
  Params changed;
  Perturb perturb;
  VisitParams(changed, perturb);
  ASSERT_NE(Values(changed), Values(Params{}));
  // Read with the reader alone: the perturbed set need not be consistent.
  Params read;
  YamlParamReader reader(YAML::Load(DumpParams(changed)), "dump");
  VisitParams(read, reader);
  reader.Finish();
  EXPECT_EQ(Values(read), Values(changed));
}

TEST_F(ConfigFileTest, MissingKeysKeepDefaultsAndAnglesAreDegrees) {
  const Params p = LoadParams(Write("camera:\n  hfov_deg: 60\npose:\n  residual: canonical\n"));
  EXPECT_DOUBLE_EQ(p.camera.hfov, 60.0 * 3.14159265358979323846 / 180.0);
  EXPECT_EQ(p.pose.residual, PoseResidual::kCanonical);
  Params expected;
  expected.camera.hfov = p.camera.hfov;
  expected.pose.residual = PoseResidual::kCanonical;
  EXPECT_EQ(Values(p), Values(expected));
}

TEST_F(ConfigFileTest, UnknownKeyNamesFileLineAndKey) {
  const std::string file = (dir_ / "test.yaml").string();
  const std::string e = LoadError("camera:\n  width: 640\npose:\n  num_pointz: 64\n");
  EXPECT_THAT(e, HasSubstr(file + ":4: key 'pose.num_pointz': unknown key"));
  EXPECT_THAT(e, HasSubstr("num_points"));  // the known keys are listed
  EXPECT_THAT(LoadError("\nposes:\n  num_points: 64\n"),
              HasSubstr(file + ":2: key 'poses': unknown key"));
}

TEST_F(ConfigFileTest, WrongTypes) {
  const std::string file = (dir_ / "test.yaml").string();
  EXPECT_THAT(LoadError("pose:\n  num_points: abc\n"),
              HasSubstr(file + ":2: key 'pose.num_points': expected an integer, got 'abc'"));
  EXPECT_THAT(LoadError("pose:\n  num_points: 64.5\n"),
              HasSubstr("key 'pose.num_points': expected an integer, got '64.5'"));
  EXPECT_THAT(LoadError("bands:\n  pose_far_m: [1, 2]\n"),
              HasSubstr(":2: key 'bands.pose_far_m': expected a number, got a list"));
  EXPECT_THAT(LoadError("bands:\n  pose_far_m: far\n"),
              HasSubstr("key 'bands.pose_far_m': expected a number, got 'far'"));
  EXPECT_THAT(LoadError("bands:\n  pose_far_m:\n"),
              HasSubstr("key 'bands.pose_far_m': expected a number, got nothing"));
  EXPECT_THAT(LoadError("bands:\n  pose_far_m: .nan\n"),
              HasSubstr("key 'bands.pose_far_m': expected a number, got '.nan'"));
  EXPECT_THAT(LoadError("pose: 5\n"),
              HasSubstr(file + ":1: key 'pose': expected a section (a map of keys), got '5'"));
  EXPECT_THAT(LoadError("- 1\n- 2\n"), HasSubstr("expected a map of keys, got a list"));
}

TEST_F(ConfigFileTest, OutOfRangeGivesTheRange) {
  const std::string file = (dir_ / "test.yaml").string();
  EXPECT_THAT(LoadError("pose:\n  num_points: 3\n"),
              HasSubstr(file + ":2: key 'pose.num_points': 3 is out of range " +
                        Allowed("pose.num_points")));
  EXPECT_THAT(
      LoadError("bands:\n  pose_far_m: 20\n"),
      HasSubstr("key 'bands.pose_far_m': 20 is out of range " + Allowed("bands.pose_far_m")));
  EXPECT_THAT(LoadError("bands:\n  pose_far_m: -1e-3\n"),
              HasSubstr("key 'bands.pose_far_m': -1e-3 is out of range (allowed: "));
  EXPECT_THAT(LoadError("tee:\n  cband_width_deg: 0.1\n"),
              HasSubstr("key 'tee.cband_width_deg': 0.1 is out of range " +
                        Allowed("tee.cband_width_deg")));
  EXPECT_THAT(Allowed("tee.cband_width_deg"), HasSubstr(" deg)"));
  EXPECT_THAT(Allowed("bands.pose_far_m"), HasSubstr(" m)"));
  EXPECT_THAT(LoadError("point_skip: 0\n"),
              HasSubstr(":1: key 'point_skip': 0 is out of range " + Allowed("point_skip")));
}

TEST_F(ConfigFileTest, BadEnumListsTheChoices) {
  EXPECT_THAT(LoadError("\n\npose:\n  residual: elliptic\n"),
              HasSubstr(":4: key 'pose.residual': 'elliptic' is not one of: along_ray, canonical"));
}

TEST_F(ConfigFileTest, InconsistentBands) {
  EXPECT_THAT(LoadError("bands:\n  pose_near_m: 1.5\n"),
              HasSubstr("inconsistent parameters: bands.pose_near_m must be less than "
                        "bands.pose_far_m"));
  EXPECT_THAT(LoadError("", {"bands.etde_far_m=1.0"}),
              HasSubstr("inconsistent parameters (after --set overrides): bands.etde_near_m"));
}

TEST_F(ConfigFileTest, DuplicateKey) {
  EXPECT_THAT(LoadError("pose:\n  num_points: 64\n  num_points: 32\n"),
              HasSubstr(":3: key 'pose.num_points': duplicate key"));
}

TEST_F(ConfigFileTest, SyntaxErrorAndMissingFile) {
  EXPECT_THAT(LoadError("pose:\n  num_points: [64\n"), HasSubstr("YAML syntax error"));
  try {
    LoadParams(dir_ / "absent.yaml");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("absent.yaml: cannot open the configuration file (no such file)"));
  }
  EXPECT_THROW(LoadParams(dir_), ConfigError);  // a directory is not an empty configuration
}

TEST_F(ConfigFileTest, OverridesApplyInOrder) {
  const fs::path file = Write("pose:\n  num_points: 100\n");
  const std::vector<std::string> overrides = {"pose.num_points=128", "tee.cband_width_deg=7.5",
                                              "pose.residual=canonical", "pose.num_points=256"};
  const Params p = LoadParams(file, overrides);
  EXPECT_EQ(p.pose.num_points, 256);
  EXPECT_DOUBLE_EQ(p.tee.cband_width, DegToRad(7.5));
  EXPECT_EQ(p.pose.residual, PoseResidual::kCanonical);
}

TEST_F(ConfigFileTest, BadOverrideSyntax) {
  EXPECT_THAT(LoadError("", {"pose.num_points"}),
              HasSubstr("--set 'pose.num_points': no '=' in the override (expected KEY=VALUE"));
  EXPECT_THAT(LoadError("", {"=5"}), HasSubstr("--set '=5': empty or blank key segment"));
  EXPECT_THAT(LoadError("", {"pose..num_points=5"}), HasSubstr("empty or blank key segment"));
  EXPECT_THAT(LoadError("", {"pose.num_points=[1,"}), HasSubstr("value is not valid YAML"));
}

TEST_F(ConfigFileTest, BadOverrideKeysAndValues) {
  EXPECT_THAT(LoadError("", {"pose.nope=1"}),
              HasSubstr("--set 'pose.nope=1': key 'pose.nope': unknown key"));
  EXPECT_THAT(LoadError("", {"nope=1"}), HasSubstr("--set 'nope=1': key 'nope': unknown key"));
  EXPECT_THAT(LoadError("", {"pose.num_points=1"}),
              HasSubstr("--set 'pose.num_points=1': key 'pose.num_points': 1 is out of range " +
                        Allowed("pose.num_points")));
  EXPECT_THAT(LoadError("", {"pose=1"}), HasSubstr("key 'pose': expected a section"));
}

TEST(DefaultConfigPath, EnvironmentOverrides) {
  ::unsetenv("ETDE_CONFIG");
  ::unsetenv("ETDE_DATA_DIR");
  // Found beside the executable (build/bin → build/config, the build's link to the source's).
  EXPECT_TRUE(fs::equivalent(DefaultConfigPath(), kDefaultFile)) << DefaultConfigPath();
  EXPECT_EQ(DefaultConfigPath().parent_path().parent_path(),
            fs::read_symlink("/proc/self/exe").parent_path().parent_path());
  ::setenv("ETDE_DATA_DIR", "/elsewhere", 1);
  EXPECT_EQ(DefaultConfigPath(), fs::path("/elsewhere/config/etde.yaml"));
  ::unsetenv("ETDE_DATA_DIR");
  ::setenv("ETDE_CONFIG", "/somewhere/else.yaml", 1);
  EXPECT_EQ(DefaultConfigPath(), fs::path("/somewhere/else.yaml"));
  ::unsetenv("ETDE_CONFIG");
}

TEST_F(ConfigFileTest, CommandLineOptions) {
  const fs::path file = Write("pose:\n  num_points: 100\n");
  CLI::App app;
  const auto options = AddConfigOptions(app);
  std::string positional;
  app.add_option("recording", positional);
  const std::string file_arg = file.string();
  std::vector<const char*> argv = {
      "prog", "--config", file_arg.c_str(), "--set", "pose.max_iterations=7",
      "REC",  "--set",    "point_skip=4"};
  app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  EXPECT_EQ(positional, "REC");
  EXPECT_EQ(options->file, file);
  EXPECT_EQ(options->overrides,
            (std::vector<std::string>{"pose.max_iterations=7", "point_skip=4"}));
  const Params p = options->Load();
  EXPECT_EQ(p.pose.num_points, 100);
  EXPECT_EQ(p.pose.max_iterations, 7);
  EXPECT_EQ(p.point_skip, 4);
}

// The reader is generic: a struct with a list of sub-structs, as the simulator's scenarios are.
struct Segment {
  double length_m = 1.0;
  double bend = 0.0;
};
struct Scenario {
  std::string name = "default";
  int seed = 1;
  std::vector<Segment> segments;
};
void Visit(Segment& s, ParamVisitor& v) {
  v.Real("length_m", s.length_m, 0.1, 100.0, "m", "segment length");
  v.AngleDeg("bend_deg", s.bend, 0.0, 180.0, "bend angle");
}
Scenario ReadScenario(const std::string& text) {
  Scenario scenario;
  YamlParamReader reader(YAML::Load(text), "scenario.yaml");
  reader.String("name", scenario.name);
  reader.Integer("seed", scenario.seed, 0, 1000, "seed");
  const YAML::Node list = reader.Child("segments");
  if (list.IsDefined() && !list.IsSequence())
    reader.Fail(list, reader.KeyPath("segments"), "expected a list of segments");
  for (std::size_t i = 0; list.IsDefined() && i < list.size(); ++i) {
    YamlParamReader element = reader.ElementReader("segments", i, list[i]);
    Segment segment;
    Visit(segment, element);
    element.Finish();
    scenario.segments.push_back(segment);
  }
  reader.Finish();
  return scenario;
}

TEST(YamlParamReader, ReadsOtherStructsWithListsAndStrictKeys) {
  const Scenario s = ReadScenario(
      "name: bend\nseed: 7\nsegments:\n  - length_m: 6\n  - length_m: 1.2\n    bend_deg: 90\n");
  EXPECT_EQ(s.name, "bend");
  EXPECT_EQ(s.seed, 7);
  ASSERT_EQ(s.segments.size(), 2u);
  EXPECT_DOUBLE_EQ(s.segments[0].length_m, 6.0);
  EXPECT_DOUBLE_EQ(s.segments[1].bend, DegToRad(90.0));
  try {
    ReadScenario("segments:\n  - length_m: 6\n  - lenght_m: 1.2\n");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scenario.yaml:3: key 'segments[1].lenght_m': unknown key"));
  }
  try {
    ReadScenario("segments:\n  - length_m: 600\n");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scenario.yaml:2: key 'segments[0].length_m': 600 is out of "
                                    "range (allowed: 0.1..100 m)"));
  }
  EXPECT_THROW(ReadScenario("name: x\nextra: 1\n"), ConfigError);
}

TEST(PointFrameNames, ParseAndReject) {
  EXPECT_EQ(ParsePointFrame("camera"), PointFrame::kCamera);
  EXPECT_EQ(ParsePointFrame("optical"), PointFrame::kOptical);
  EXPECT_THROW(ParsePointFrame("Optical"), ConfigError);
  EXPECT_THROW(ParsePointFrame(""), ConfigError);
}

}  // namespace
}  // namespace etde::io
