// A FrameReport as one line of the offline results (docs/conventions.md "Offline results"), shared
// by etde-offline, etde-eval and the DDS monitor/tests so every tool writes the same JSON.
//
// What is written, exactly:
//   {"frame", "odometer_m", "pipe_type", "pose", "elbow", "tee"} in this order, and with the
//   tracked features (FeatureTracker) "tracks" after them: an array of the frame's tracks in
//   order of id, each {"id", "kind", "status", "first_seen_odometer_m", "detections",
//   "theta_deg", "theta_sigma_deg", "radius_m", "radius_sigma_m", "distance_m",
//   "distance_sigma_m", "length_m", "length_sigma_m"}; a value and its σ are null together when
//   the track does not know it.
//   - "pose" is an object of seven numbers when the pose fit succeeded (PoseResult::ok()), and an
//     object whose seven fields are all null when it failed (the reason goes to stderr, see
//     DescribeDiagnostics). Diameters and offsets in metres, angles in degrees.
//   - "elbow" is an object exactly when pipe_type is "elbow", "tee" exactly when pipe_type is
//     "tee"; otherwise null. So at most one of them is an object, and a reader can test either
//     pipe_type or the object. Inside the object, a parameter the frame could not support is null.
//   - theta_deg is wrapped into (-180, 180] (docs/conventions.md "Direction angles").
//   - Numbers are written with the shortest text that reads back to the same double (at most 17
//     significant digits), so comparisons at 1e-6 are limited only by the computation.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "etde/estimates.h"
#include "etde/feature_tracker.h"
#include "etde/preview_sampler.h"

namespace etde::offline {

using Json = nlohmann::ordered_json;

// The JSON object of one frame (key order as in docs/conventions.md).
Json ReportToJson(const FrameReport& report);

// ReportToJson(report) as one line of text, without the trailing newline.
std::string ReportToJsonLine(const FrameReport& report);

// The "tracks" array of a frame (FeatureTracker's output after its report).
Json TracksToJson(const FeatureTracks& tracks);
// What etde-offline prints: ReportToJson(report) followed by "tracks".
Json ReportToJson(const FrameReport& report, const FeatureTracks& tracks);
std::string ReportToJsonLine(const FrameReport& report, const FeatureTracks& tracks);
// A preview sample (preview_sampler.h) as one JSON object (docs/conventions.md "Preview
// lines"), written alike by etde-offline --preview and etde-monitor --preview:
//   {"frame", "stamp_ns" (null without a stamp), "odometer_m", "band_near_m", "band_far_m",
//    "band_points", "stride", "points": [[x, y, z, intensity], ...]} (camera frame, metres).
// Each float32 is written as the shortest double text that reads back to it, so two producers
// of the same points write the same text.
Json PreviewToJson(const PreviewCloud& preview);

// What a reader of stdout cannot see but a person debugging wants (for stderr): the pose
// failure reason, a degraded report, a detected feature the class did not take (e.g. the tee
// path also fired on an elbow frame). Empty when there is nothing to say.
std::string DescribeDiagnostics(const FrameReport& report);

// Compares two offline-result objects key by key: the same keys, the same null-ness, equal
// strings and integers, and numbers within `tolerance` (absolute). Returns an empty string when
// they match, else the first difference as "key.path: A vs B". Used by tests and the DDS
// integration test to check that two producers wrote the same results.
std::string CompareReportJson(const nlohmann::json& a, const nlohmann::json& b, double tolerance);

}  // namespace etde::offline
