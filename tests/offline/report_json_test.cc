// The offline-results JSON of one FrameReport against docs/conventions.md: keys, order, types,
// units (degrees, metres), nulls for unknowns, the presence rule of "elbow"/"tee", wrapping of
// θ, round-trip precision, and the comparison helper.
#include "etde/offline/report_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "etde/params.h"

namespace etde::offline {
namespace {

using nlohmann::json;

template <typename Json>
std::vector<std::string> Keys(const Json& object) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : object.items()) keys.push_back(key);
  return keys;
}

// Parsed back from text with key order kept, as a reader of stdout sees it.
nlohmann::ordered_json Line(const FrameReport& report) {
  return nlohmann::ordered_json::parse(ReportToJsonLine(report));
}

TEST(ReportJson, BendInsideGivesStateArcAndDegrees) {
  FrameReport r;
  r.bend.state = BendState::kInside;
  r.bend.arc_m = 0.35;
  r.bend.remaining_m = 0.85;
  r.bend.theta = DegToRad(190.0);  // wrapped into (-180, 180]
  r.bend.radius = 0.762;
  r.bend.length = 1.2;
  const auto j = Line(r);
  ASSERT_TRUE(j["bend"].is_object());
  EXPECT_EQ(Keys(j["bend"]),
            (std::vector<std::string>{"state", "start_distance_m", "arc_m", "remaining_m",
                                      "theta_deg", "radius_m", "length_m"}));
  EXPECT_EQ(j["bend"]["state"], "inside");
  EXPECT_TRUE(j["bend"]["start_distance_m"].is_null());
  EXPECT_DOUBLE_EQ(j["bend"]["arc_m"].get<double>(), 0.35);
  EXPECT_DOUBLE_EQ(j["bend"]["remaining_m"].get<double>(), 0.85);
  EXPECT_NEAR(j["bend"]["theta_deg"].get<double>(), -170.0, 1e-9);
  EXPECT_DOUBLE_EQ(j["bend"]["radius_m"].get<double>(), 0.762);
  EXPECT_DOUBLE_EQ(j["bend"]["length_m"].get<double>(), 1.2);
}

FrameReport StraightReport() {
  FrameReport r;
  r.frame_index = 12;
  r.odometer_m = 4.61;
  r.pipe_type = PipeType::kStraight;
  r.pose.status = PoseStatus::kOk;
  r.pose.pose = PipePose{
      0.4842, 0.4801, std::numbers::pi / 2, DegToRad(-1.5), DegToRad(2.25), 0.011, -0.007, 0.0};
  return r;
}

TEST(ReportJson, StraightFrameHasExactlyTheConventionKeys) {
  const auto j = Line(StraightReport());
  EXPECT_EQ(Keys(j), (std::vector<std::string>{"frame", "odometer_m", "pipe_type", "pose", "elbow",
                                               "tee", "bend"}));
  EXPECT_TRUE(j["bend"].is_null());  // no elbow known
  EXPECT_TRUE(j["frame"].is_number_integer());
  EXPECT_EQ(j["frame"], 12);
  EXPECT_DOUBLE_EQ(j["odometer_m"].get<double>(), 4.61);
  EXPECT_EQ(j["pipe_type"], "straight");
  EXPECT_TRUE(j["elbow"].is_null());
  EXPECT_TRUE(j["tee"].is_null());
  const auto& pose = j["pose"];
  EXPECT_EQ(Keys(pose), (std::vector<std::string>{"d_max", "d_min", "roll_deg", "pitch_deg",
                                                  "yaw_deg", "dy", "dz"}));
  EXPECT_DOUBLE_EQ(pose["d_max"].get<double>(), 0.4842);
  EXPECT_DOUBLE_EQ(pose["d_min"].get<double>(), 0.4801);
  EXPECT_NEAR(pose["roll_deg"].get<double>(), 90.0, 1e-12);
  EXPECT_NEAR(pose["pitch_deg"].get<double>(), -1.5, 1e-12);
  EXPECT_NEAR(pose["yaw_deg"].get<double>(), 2.25, 1e-12);
  EXPECT_DOUBLE_EQ(pose["dy"].get<double>(), 0.011);
  EXPECT_DOUBLE_EQ(pose["dz"].get<double>(), -0.007);
  EXPECT_EQ(ReportToJsonLine(StraightReport()).find('\n'), std::string::npos);
}

TEST(ReportJson, ElbowFrameCarriesTheElbowObjectOnly) {
  FrameReport r = StraightReport();
  r.pipe_type = PipeType::kElbow;
  ElbowEstimate e;
  e.detected = true;
  e.theta = DegToRad(200.0);  // wraps to -160
  e.radius = 0.762;
  e.distance = 1.31;
  e.length = std::nullopt;  // not estimated in this frame
  r.elbow = e;
  TeeEstimate t;
  t.detected = true;  // the tee path fired too; the elbow takes precedence (§4.2)
  t.theta = 0.1;
  r.tee = t;
  const auto j = Line(r);
  EXPECT_EQ(j["pipe_type"], "elbow");
  ASSERT_TRUE(j["elbow"].is_object());
  EXPECT_EQ(Keys(j["elbow"]),
            (std::vector<std::string>{"theta_deg", "radius_m", "distance_m", "length_m"}));
  EXPECT_NEAR(j["elbow"]["theta_deg"].get<double>(), -160.0, 1e-12);
  EXPECT_DOUBLE_EQ(j["elbow"]["radius_m"].get<double>(), 0.762);
  EXPECT_DOUBLE_EQ(j["elbow"]["distance_m"].get<double>(), 1.31);
  EXPECT_TRUE(j["elbow"]["length_m"].is_null());
  EXPECT_TRUE(j["tee"].is_null());
  EXPECT_NE(DescribeDiagnostics(r).find("tee path also detected"), std::string::npos);
}

TEST(ReportJson, TeeFrameCarriesTheTeeObjectOnly) {
  FrameReport r = StraightReport();
  r.pipe_type = PipeType::kTee;
  ElbowEstimate e;  // the elbow path ran and found nothing
  r.elbow = e;
  TeeEstimate t;
  t.detected = true;
  t.theta = -std::numbers::pi;  // -180 is written as 180: the range is (-180, 180]
  t.radius = 0.2421;
  t.distance = 1.52;
  t.length = 0.4842;
  r.tee = t;
  const auto j = Line(r);
  EXPECT_EQ(j["pipe_type"], "tee");
  EXPECT_TRUE(j["elbow"].is_null());
  ASSERT_TRUE(j["tee"].is_object());
  EXPECT_EQ(Keys(j["tee"]),
            (std::vector<std::string>{"theta_deg", "radius_m", "distance_m", "length_m"}));
  EXPECT_NEAR(j["tee"]["theta_deg"].get<double>(), 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(j["tee"]["radius_m"].get<double>(), 0.2421);
  EXPECT_DOUBLE_EQ(j["tee"]["length_m"].get<double>(), 0.4842);
}

TEST(ReportJson, AFeatureClassWithoutItsEstimateHasAllNullParameters) {
  FrameReport r = StraightReport();
  r.pipe_type = PipeType::kElbow;  // e.g. a monitor that got the class but not EDE's result
  r.degraded = true;
  const auto j = Line(r);
  ASSERT_TRUE(j["elbow"].is_object());
  for (const auto& [key, value] : j["elbow"].items()) EXPECT_TRUE(value.is_null()) << key;
  EXPECT_NE(DescribeDiagnostics(r).find("degraded"), std::string::npos);
}

TEST(ReportJson, FailedPoseGivesNullPoseFieldsAndAReasonForStderr) {
  FrameReport r = StraightReport();
  r.pose.status = PoseStatus::kTooFewPoints;
  r.pose.num_sampled = 5;
  const auto j = Line(r);
  ASSERT_TRUE(j["pose"].is_object());
  EXPECT_EQ(j["pose"].size(), 7u);
  for (const auto& [key, value] : j["pose"].items()) EXPECT_TRUE(value.is_null()) << key;
  const std::string why = DescribeDiagnostics(r);
  EXPECT_NE(why.find("too_few_points"), std::string::npos) << why;
  EXPECT_TRUE(DescribeDiagnostics(StraightReport()).empty());
}

TEST(ReportJson, NonFiniteNumbersAreWrittenAsNull) {
  FrameReport r = StraightReport();
  r.pipe_type = PipeType::kTee;
  TeeEstimate t;
  t.detected = true;
  t.radius = std::numeric_limits<double>::quiet_NaN();
  t.distance = std::numeric_limits<double>::infinity();
  r.tee = t;
  const auto j = Line(r);
  EXPECT_TRUE(j["tee"]["radius_m"].is_null());
  EXPECT_TRUE(j["tee"]["distance_m"].is_null());
  EXPECT_TRUE(j["tee"]["theta_deg"].is_null());
}

TEST(ReportJson, NumbersReadBackToTheSameDouble) {
  FrameReport r = StraightReport();
  r.odometer_m = 1.0 / 3.0;
  r.pose.pose.dy = 1e-7 / 3.0;
  r.pose.pose.roll = 0.123456789012345678;
  const auto j = Line(r);
  EXPECT_EQ(j["odometer_m"].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(j["pose"]["dy"].get<double>(), 1e-7 / 3.0);
  EXPECT_NEAR(j["pose"]["roll_deg"].get<double>(), RadToDeg(0.123456789012345678), 1e-13);
}

TEST(ReportJson, TracksFollowTheFrameKeysWithValueAndSigmaInConventionUnits) {
  FeatureTracks tracks;
  tracks.count = 2;
  FeatureTrack& a = tracks.tracks[0];
  a.id = 3;
  a.kind = TrackKind::kElbow;
  a.status = TrackStatus::kConfirmed;
  a.first_seen_odometer_m = 4.25;
  a.detections = 7;
  a.theta = {true, -std::numbers::pi, DegToRad(0.5), 7, 0};  // −180° is written as 180°
  a.radius = {true, 0.76, 0.02, 6, 1};
  a.distance = {true, 1.25, 0.015, 7, 0};
  FeatureTrack& b = tracks.tracks[1];
  b.id = 4;
  b.kind = TrackKind::kTee;
  b.status = TrackStatus::kTentative;
  b.detections = 1;
  const auto j = nlohmann::ordered_json::parse(ReportToJsonLine(StraightReport(), tracks));
  EXPECT_EQ(Keys(j), (std::vector<std::string>{"frame", "odometer_m", "pipe_type", "pose", "elbow",
                                               "tee", "bend", "tracks"}));
  // The keys before "tracks" are exactly the per-frame JSON.
  auto without = j;
  without.erase("tracks");
  EXPECT_EQ(without.dump(), ReportToJsonLine(StraightReport()));
  ASSERT_EQ(j["tracks"].size(), 2u);
  const auto& t = j["tracks"][0];
  EXPECT_EQ(Keys(t), (std::vector<std::string>{"id", "kind", "status", "first_seen_odometer_m",
                                               "detections", "theta_deg", "theta_sigma_deg",
                                               "radius_m", "radius_sigma_m", "distance_m",
                                               "distance_sigma_m", "length_m", "length_sigma_m"}));
  EXPECT_EQ(t["id"], 3);
  EXPECT_EQ(t["kind"], "elbow");
  EXPECT_EQ(t["status"], "confirmed");
  EXPECT_EQ(t["first_seen_odometer_m"].get<double>(), 4.25);
  EXPECT_EQ(t["detections"], 7);
  EXPECT_DOUBLE_EQ(t["theta_deg"].get<double>(), 180.0);
  EXPECT_NEAR(t["theta_sigma_deg"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(t["radius_m"].get<double>(), 0.76);
  EXPECT_EQ(t["radius_sigma_m"].get<double>(), 0.02);
  EXPECT_EQ(t["distance_m"].get<double>(), 1.25);
  EXPECT_EQ(t["distance_sigma_m"].get<double>(), 0.015);
  EXPECT_TRUE(t["length_m"].is_null());
  EXPECT_TRUE(t["length_sigma_m"].is_null());
  const auto& u = j["tracks"][1];
  EXPECT_EQ(u["kind"], "tee");
  EXPECT_EQ(u["status"], "tentative");
  for (const char* key : {"theta_deg", "theta_sigma_deg", "radius_m", "distance_sigma_m"})
    EXPECT_TRUE(u[key].is_null()) << key;
  tracks.count = 0;
  EXPECT_TRUE(ReportToJson(StraightReport(), tracks)["tracks"].empty());
}

TEST(CompareReportJson, ToleranceNullnessAndKeys) {
  FrameReport r = StraightReport();
  r.pipe_type = PipeType::kElbow;
  ElbowEstimate e;
  e.detected = true;
  e.radius = 0.75;
  r.elbow = e;
  const json a = json::parse(ReportToJsonLine(r));
  json b = a;
  EXPECT_EQ(CompareReportJson(a, b, 1e-6), "");
  b["elbow"]["radius_m"] = 0.75 + 5e-7;
  EXPECT_EQ(CompareReportJson(a, b, 1e-6), "");
  b["elbow"]["radius_m"] = 0.75 + 2e-6;
  EXPECT_NE(CompareReportJson(a, b, 1e-6).find("elbow.radius_m"), std::string::npos);
  b = a;
  b["elbow"]["theta_deg"] = 1.0;  // null vs number
  EXPECT_NE(CompareReportJson(a, b, 1e-6).find("elbow.theta_deg"), std::string::npos);
  b = a;
  b["pipe_type"] = "tee";
  EXPECT_NE(CompareReportJson(a, b, 1e-6).find("pipe_type"), std::string::npos);
  b = a;
  b.erase("tee");
  EXPECT_NE(CompareReportJson(a, b, 1e-6).find("tee"), std::string::npos);
  b = a;
  b["extra"] = 1;
  EXPECT_NE(CompareReportJson(a, b, 1e-6).find("extra"), std::string::npos);
}

}  // namespace
}  // namespace etde::offline
