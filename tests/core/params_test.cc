#include "etde/params.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace etde {
namespace {

// Collects every key path and checks each default lies in its declared range.
class KeyCollector : public ParamVisitor {
 public:
  std::set<std::string> keys;
  std::string prefix;
  int out_of_range = 0;

  void BeginSection(std::string_view name) override { prefix += std::string(name) + "."; }
  void EndSection() override {
    prefix.pop_back();
    prefix.erase(prefix.rfind('.') == std::string::npos ? 0 : prefix.rfind('.') + 1);
  }
  void Add(std::string_view key) { EXPECT_TRUE(keys.insert(prefix + std::string(key)).second); }
  void Real(std::string_view key, double& v, double lo, double hi, std::string_view,
            std::string_view) override {
    Add(key);
    out_of_range += !(v >= lo && v <= hi);
  }
  void AngleDeg(std::string_view key, double& rad, double lo, double hi,
                std::string_view) override {
    Add(key);
    EXPECT_TRUE(key.ends_with("_deg")) << key;
    out_of_range += !(RadToDeg(rad) >= lo && RadToDeg(rad) <= hi);
  }
  void Integer(std::string_view key, int& v, int lo, int hi, std::string_view) override {
    Add(key);
    out_of_range += !(v >= lo && v <= hi);
  }
  void Flag(std::string_view key, bool&, std::string_view) override { Add(key); }
  void Choice(std::string_view key, int& i, std::span<const std::string_view> names,
              std::string_view) override {
    Add(key);
    out_of_range += !(i >= 0 && i < static_cast<int>(names.size()));
  }
};

TEST(Params, DefaultsAreTable4AndInRange) {
  Params p;
  EXPECT_EQ(p.pose.num_points, 64);
  EXPECT_DOUBLE_EQ(p.pose.band_thickness_m, 0.050);
  EXPECT_DOUBLE_EQ(p.detection.annulus_width_m, 0.020);
  EXPECT_DOUBLE_EQ(p.elbow.xband_width_m, 0.100);
  EXPECT_DOUBLE_EQ(p.elbow.plane_distance_m, 0.050);
  EXPECT_DOUBLE_EQ(p.elbow.pipe_radius_m, 0.2421);
  EXPECT_NEAR(RadToDeg(p.tee.cband_width), 5.0, 1e-12);
  EXPECT_EQ(p.point_skip, 8);
  KeyCollector c;
  VisitParams(p, c);
  EXPECT_EQ(c.out_of_range, 0);
  EXPECT_TRUE(c.keys.count("pose.num_points"));
  EXPECT_TRUE(c.keys.count("tee.cband_width_deg"));
  EXPECT_TRUE(c.keys.count("point_skip"));
  EXPECT_TRUE(c.prefix.empty()) << "sections are balanced";
  EXPECT_EQ(CheckParamsConsistency(p), "");
}

TEST(Params, ConsistencyNamesTheKeys) {
  Params p;
  p.bands.pose_far_m = 0.4;
  EXPECT_NE(CheckParamsConsistency(p).find("bands.pose_near_m"), std::string::npos);
  p = Params{};
  p.bands.etde_far_m = 1.0;
  EXPECT_NE(CheckParamsConsistency(p).find("bands.etde_near_m"), std::string::npos);
  p = Params{};
  p.pose.min_inliers = 100;
  EXPECT_NE(CheckParamsConsistency(p).find("pose.min_inliers"), std::string::npos);
}

}  // namespace
}  // namespace etde
