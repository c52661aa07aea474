// The Foxglove channels of the surface station (docs/conventions.md "Foxglove channels"): the one
// definition both the live Foxglove WebSocket server and the MCAP recordings use, and the
// encoders that turn core and monitor types into their messages. Every channel is JSON-encoded
// with a JSON Schema ("jsonschema"): etde's own messages with etde's schemas (the report's is
// docs/schemas/offline-report.schema.json without "tracks"), the 3D ones with Foxglove's
// well-known schema names (foxglove.PointCloud, foxglove.SceneUpdate, foxglove.FrameTransform),
// which Foxglove and Lichtblick recognise by name. No protobuf.
//
// Frames: "pipe" is the straight-pipe frame S of the report's frame (origin on the axis at the
// camera's projection, X_S along the axis), "camera" the camera frame C; the transform channel
// gives the camera's pose in "pipe". Units are SI (metres, radians inside the quaternions);
// etde's JSON keeps the offline results' units (degrees with _deg).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "etde/estimates.h"
#include "etde/feature_tracker.h"
#include "etde/foxglove/channel_spec.h"
#include "etde/preview_sampler.h"

namespace etde::foxglove {

// The channels, in the order of Channels() (index = static_cast<int>(Channel); a server that
// numbers channels from 1 gives channel c the id static_cast<int>(c) + 1).
enum class Channel {
  kReport,     // /etde/report: one per fused report, ReportToJson(report) (no "tracks")
  kTracks,     // /etde/tracks: one per report, {"frame", "odometer_m", "tracks"}
  kHealth,     // /etde/health: the latest health of every component, on each health sample
  kPreview,    // /etde/preview: foxglove.PointCloud of the preview samples, frame "camera"
  kScene,      // /etde/scene: foxglove.SceneUpdate per report, frame "pipe"
  kTransform,  // /etde/transform: foxglove.FrameTransform "pipe" -> "camera", trusted poses only
};
inline constexpr int kChannelCount = 6;

// The fixed channel list, in the order of Channel.
const std::vector<ChannelSpec>& Channels();
const ChannelSpec& Spec(Channel channel);

inline constexpr const char* kPipeFrame = "pipe";
inline constexpr const char* kCameraFrame = "camera";

// /etde/report: exactly etde::offline::ReportToJsonLine(report) (the offline results' line
// before "tracks"), so a recording's reports equal etde-offline's and etde-monitor's lines.
std::string EncodeReport(const FrameReport& report);

// /etde/tracks: {"frame", "odometer_m", "tracks": etde::offline::TracksToJson(tracks)}.
std::string EncodeTracks(const FeatureTracks& tracks);

// /etde/health: {"components": [...]}, the given rows in the given order; each row a health
// sample as etde::dds::HealthToJson writes it (the caller keeps the latest per component).
std::string EncodeHealth(const std::vector<nlohmann::ordered_json>& components);

// /etde/preview: the preview's points as a foxglove.PointCloud in frame "camera": fields x, y,
// z, intensity (float32, little-endian, offsets 0, 4, 8, 12; point_stride 16), data base64.
std::string EncodePreview(const PreviewCloud& preview);

// What the scene draws besides the features: the straight pipe from `pipe_behind_m` behind
// the camera to `pipe_ahead_m` ahead of it (or to the elbow's S_E / the tee's near wall when
// the report measured it).
struct SceneOptions {
  double pipe_behind_m = 0.5;
  double pipe_ahead_m = 3.0;
};

// /etde/scene: a foxglove.SceneUpdate in frame "pipe" that deletes every entity and adds
//   "pipe" (with a trusted pose): a cylinder on X_S of diameters D_max (along the ovality
//     angle) and D_min;
//   "elbow" (pipe_type elbow, θ_E and R_E known): the centreline from S_E (Δx_E ahead, 0 when
//     unknown) over the bend angle l_E / R_E (90° when l_E is unknown) and wall rings of the
//     pipe's radius along it;
//   "tee" (pipe_type tee, θ_T and r_B known): the branch, a cylinder of diameter 2 r_B on the
//     axis x_c = Δx_T + r_B toward θ_T;
//   "track/<id>" for each track with a known Δx: a sphere on the wall at Δx toward θ and a
//     label "#id kind status Δx m".
std::string EncodeScene(const FrameReport& report, const FeatureTracks& tracks,
                        const SceneOptions& options = {});

// /etde/transform: the camera's pose in the pipe frame (p_S = R p_C + (0, dy, dz), R =
// Rz(yaw) Ry(pitch) Rx(roll); docs/conventions.md "Pose") as a foxglove.FrameTransform with
// parent "pipe" and child "camera"; nullopt when the report's pose is not trusted.
std::optional<std::string> EncodeTransform(const FrameReport& report);

// The messages of one fused report: /etde/report, /etde/scene (drawn with `tracks`, the latest
// tracks known) and, when its pose is trusted, /etde/transform — the one mapping from a report
// to channels, used by the MCAP recordings (Recording::WriteReport) and etde-monitor's live
// server. Each message is encoded once, and only when wants(channel) is true (a recording takes
// every channel, the live server only those with a subscriber); put(channel, message) gets it.
template <typename Wants, typename Put>
void EmitReport(const FrameReport& report, const FeatureTracks& tracks, Wants&& wants, Put&& put) {
  if (wants(Channel::kReport)) put(Channel::kReport, EncodeReport(report));
  if (wants(Channel::kScene)) put(Channel::kScene, EncodeScene(report, tracks));
  if (wants(Channel::kTransform)) {
    if (std::optional<std::string> transform = EncodeTransform(report))
      put(Channel::kTransform, std::move(*transform));
  }
}

}  // namespace etde::foxglove
