// The QoS of every etde topic, in one table. deploy/README.md shows it as `--qos-table` prints
// it (tests/docs checks that the two agree); the other documents point there.
// Deadlines derive from the frame period T = 1 / camera.rate_hz: a stream that misses 2.5
// frames in a row is late, which tolerates one dropped frame plus jitter yet flags a stalled
// or dead producer within a quarter of a second at 10 Hz. The frame topic's 2.5 T is checked by
// its reader (ETDE, arrival_deadline.h) instead of DDS: Cyclone 0.10 moves a sample over shared
// memory only when the topic's deadline is infinite.
#pragma once

#include <dds/dds.h>

#include <array>
#include <cstddef>
#include <string_view>

namespace etde::dds {

enum class Topic : int {
  kFrame = 0,
  kPose,
  kElbowWork,
  kTeeWork,
  kElbowEstimate,
  kTeeEstimate,
  kReport,
  kHealth,
  kFeature,
  kPreview,
  kFrameShm,  // the last: kNumTopics counts up to it
};
inline constexpr int kNumTopics = static_cast<int>(Topic::kFrameShm) + 1;

enum class Reliability { kReliable, kBestEffort };
enum class Durability { kVolatile, kTransientLocal };

struct TopicQos {
  Topic topic;
  std::string_view name;  // DDS topic name
  std::string_view type;  // fully scoped IDL type
  Reliability reliability;
  int history_depth;        // KEEP_LAST depth (writer and reader)
  double deadline_periods;  // deadline = this × frame period; 0 = infinite
  double deadline_fixed_s;  // deadline in seconds when not tied to the frame period
  // A deadline of this × frame period that the reader checks itself (arrival_deadline.h), for
  // a topic with no DDS deadline; 0 = none. Misses count in health as DDS's would.
  double supervised_periods;
  double liveliness_lease_s;  // AUTOMATIC liveliness with this lease
  Durability durability;
  std::string_view why;
};

// clang-format off
inline constexpr std::array<TopicQos, kNumTopics> kQosTable = {{
  {Topic::kFrame, "etde/frame", "etde::msg::PointCloudFrame", Reliability::kReliable, 2, 0, 0, 2.5, 1.0,
   Durability::kVolatile, "4.9 MB frames: depth 2 bounds memory; a slow reader loses the older frame (counted as a sequence gap) instead of stalling the camera; no DDS deadline so that Cyclone takes the shared-memory path on one machine (it requires an infinite one): ETDE checks the arrival against 2.5 T itself"},
  {Topic::kPose, "etde/pose", "etde::msg::PoseEstimate", Reliability::kReliable, 8, 2.5, 0, 0, 1.0,
   Durability::kVolatile, "small, every frame"},
  {Topic::kElbowWork, "etde/work/elbow", "etde::msg::ElbowWorkItem", Reliability::kReliable, 2, 2.5, 0, 0, 1.0,
   Durability::kVolatile, "frame k's points for EDE (Fig. 14); an item older than k-1 is useless"},
  {Topic::kTeeWork, "etde/work/tee", "etde::msg::TeeWorkItem", Reliability::kReliable, 2, 2.5, 0, 0, 1.0,
   Durability::kVolatile, "frame k's points for TDE (Fig. 14)"},
  {Topic::kElbowEstimate, "etde/estimate/elbow", "etde::msg::ElbowEstimate", Reliability::kReliable, 8, 2.5, 0, 0, 0.5,
   Durability::kVolatile, "EDE results; a short lease makes a dead EDE visible within 0.5 s"},
  {Topic::kTeeEstimate, "etde/estimate/tee", "etde::msg::TeeEstimate", Reliability::kReliable, 8, 2.5, 0, 0, 0.5,
   Durability::kVolatile, "TDE results"},
  {Topic::kReport, "etde/report", "etde::msg::FrameReport", Reliability::kReliable, 32, 2.5, 0, 0, 1.0,
   Durability::kVolatile, "every fused report reaches the surface station"},
  {Topic::kHealth, "etde/health", "etde::msg::Health", Reliability::kReliable, 1, 0, 2.5, 0, 1.0,
   Durability::kTransientLocal, "keyed by component, 1 Hz + on change; a late monitor gets the last state"},
  {Topic::kFeature, "etde/feature", "etde::msg::FeatureTracks", Reliability::kReliable, 32, 2.5, 0, 0, 1.0,
   Durability::kVolatile, "the tracks after every fused report, like etde/report: reliable and as deep, so the controller sees every close; each sample carries the whole state, so volatile"},
  {Topic::kPreview, "etde/preview", "etde::msg::PreviewCloud", Reliability::kReliable, 1, 0, 0, 0, 1.0,
   Durability::kVolatile, "<= 1 Hz, <= 50 kB, for the surface: reliable so a lossy tether repairs a sample (best-effort loses one whenever any of its ~33 IP fragments is lost); keep-last 1 so the writer holds only the newest (48 kB) and drops an unacknowledged older one: Cyclone never throttles a keep-last writer, so a stopped or slow surface never blocks it (tests/dds preview_test.cc); no deadline: there is none while the pose is untrusted, which is no fault (the monitor shows its age)"},
  {Topic::kFrameShm, "etde/frame/shm", "etde::msg::PointCloudFrameShm", Reliability::kReliable, 2, 0, 0, 2.5, 1.0,
   Durability::kVolatile, "etde/frame on shared memory (a frame of <= 640x480 points, camera and ETDE on one machine): a fixed-size type, so the camera writes into a loaned chunk and ETDE reads it in place; the QoS of etde/frame, for the same reasons"},
}};
// clang-format on

// QosOf(topic) is kQosTable[topic]: row i must be topic i.
constexpr bool QosTableFollowsTopicOrder() {
  for (int i = 0; i < kNumTopics; ++i) {
    if (static_cast<int>(kQosTable[static_cast<std::size_t>(i)].topic) != i) return false;
  }
  return true;
}
static_assert(QosTableFollowsTopicOrder(), "kQosTable's rows must be in Topic order");

const TopicQos& QosOf(Topic topic);

// Builds the reader/writer QoS of `topic` for frame period `frame_period_s` (caller deletes
// with dds_delete_qos). Writer and reader get the same QoS, so they always match.
dds_qos_t* MakeQos(Topic topic, double frame_period_s);

// DDS deadline of `topic` in seconds (0 = infinite).
double DeadlineSeconds(Topic topic, double frame_period_s);
// The deadline the reader of `topic` checks itself, in seconds (0 = none; TopicQos).
double SupervisedDeadlineSeconds(Topic topic, double frame_period_s);

// The table as Markdown, for --qos-table and the docs.
void PrintQosTable(double frame_period_s);

// Name of a QoS policy as Cyclone numbers them (dds_qos_policy_id_t, the number that
// REQUESTED/OFFERED_INCOMPATIBLE_QOS report and etde/health carries), e.g. 4 -> "DEADLINE";
// "NONE" for 0 and "UNKNOWN" for a number Cyclone does not define.
std::string_view QosPolicyName(int policy_id);

}  // namespace etde::dds
