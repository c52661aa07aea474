// The DDS sample path, as a component receives it: the bytes of one serialized sample (the
// encapsulation header and CDR body Cyclone hands its deserializer), Cyclone's own checks
// (dds_stream_normalize_data, what it runs on every received sample), deserialisation into
// the wire type (dds_stream_read), then our sample checks (CheckFrame, CheckWorkItem) and
// what the receiving component does with an accepted sample: the core (EtdePipeline,
// ElbowEstimator, TeeEstimator), the conversions and the monitor's JSON. The first input byte
// picks the wire type; nothing may crash, whatever width, height, count or float arrives.
#include <dds/ddsi/ddsi_cdrstream.h>

#include <cmath>
#include <vector>

#include "etde/dds/convert.h"
#include "etde/dds/health_json.h"
#include "etde/elbow_estimator.h"
#include "etde/offline/report_json.h"
#include "etde/params.h"
#include "etde/pipeline.h"
#include "etde/tee_estimator.h"
#include "etde_msgs.h"
#include "fuzz_support.h"

namespace {

using etde::dds::SampleCheck;

const dds_topic_descriptor_t* const kTypes[] = {
    &etde_msg_PointCloudFrame_desc, &etde_msg_ElbowWorkItem_desc, &etde_msg_TeeWorkItem_desc,
    &etde_msg_PoseEstimate_desc,    &etde_msg_ElbowEstimate_desc, &etde_msg_TeeEstimate_desc,
    &etde_msg_FrameReport_desc,     &etde_msg_FeatureTracks_desc, &etde_msg_PreviewCloud_desc,
    &etde_msg_Health_desc,
};
constexpr std::size_t kNumTypes = sizeof kTypes / sizeof kTypes[0];

const etde::Params& DefaultParams() {
  static const etde::Params params;
  return params;
}

void UseFrame(const etde_msg_PointCloudFrame& msg) {
  if (etde::dds::CheckFrame(msg) != SampleCheck::kOk) return;
  // What CheckFrame accepts, the pose component hands to the core.
  ETDE_FUZZ_CHECK(static_cast<std::uint64_t>(msg.xyzi._length) == 4ull * msg.width * msg.height);
  etde::Frame frame;
  etde::dds::WireToFrame(msg, frame);
  ETDE_FUZZ_CHECK(frame.points.size() == static_cast<std::size_t>(frame.width) * frame.height);
  etde::EtdePipeline pipeline(DefaultParams());
  const etde::FrameReport& report = pipeline.Process(frame);
  ETDE_FUZZ_CHECK(report.frame_index == msg.frame_index);
}

template <typename Estimator, typename WorkItem, typename WireItem>
void UseWorkItem(const WireItem& msg) {
  if (etde::dds::CheckWorkItem(msg.header, msg.xyzi) != SampleCheck::kOk) return;
  WorkItem item;
  etde::dds::WorkItemFromWire(msg.header, msg.xyzi, item.header, item.points);
  ETDE_FUZZ_CHECK(item.points.size() == msg.xyzi._length / 4);
  Estimator estimator(DefaultParams());
  estimator.Process(item);
}

void Use(std::size_t type, const void* sample) {
  switch (type) {
    case 0:
      UseFrame(*static_cast<const etde_msg_PointCloudFrame*>(sample));
      break;
    case 1:
      UseWorkItem<etde::ElbowEstimator, etde::ElbowWorkItem>(
          *static_cast<const etde_msg_ElbowWorkItem*>(sample));
      break;
    case 2:
      UseWorkItem<etde::TeeEstimator, etde::TeeWorkItem>(
          *static_cast<const etde_msg_TeeWorkItem*>(sample));
      break;
    case 3:
      break;  // PoseEstimate: the tether forwards it as it is
    case 4:
      (void)etde::dds::ElbowFromWire(*static_cast<const etde_msg_ElbowEstimate*>(sample));
      break;
    case 5:
      (void)etde::dds::TeeFromWire(*static_cast<const etde_msg_TeeEstimate*>(sample));
      break;
    case 6: {
      const etde::FrameReport report =
          etde::dds::ReportFromWire(*static_cast<const etde_msg_FrameReport*>(sample));
      (void)etde::offline::ReportToJsonLine(report);
      (void)etde::offline::DescribeDiagnostics(report);
      break;
    }
    case 7: {
      const etde::FeatureTracks tracks =
          etde::dds::TracksFromWire(*static_cast<const etde_msg_FeatureTracks*>(sample));
      ETDE_FUZZ_CHECK(tracks.count >= 0 && tracks.count <= etde::kMaxTracks);
      (void)etde::offline::TracksToJson(tracks).dump();
      break;
    }
    case 8: {
      const etde::PreviewCloud preview =
          etde::dds::PreviewFromWire(*static_cast<const etde_msg_PreviewCloud*>(sample));
      (void)etde::offline::PreviewToJson(preview).dump();
      break;
    }
    case 9:
      // As the monitor's event log writes it (strings need not be UTF-8).
      (void)etde::dds::HealthToJson(*static_cast<const etde_msg_Health*>(sample))
          .dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5 || size > 0x7fffffff) return 0;
  const std::size_t type = data[0] % kNumTypes;
  // Encapsulation identifier (big-endian, as on the wire): plain CDR (XCDR1) or plain CDR2
  // (XCDR2), big- or little-endian; the two option bytes are ignored, as Cyclone does.
  const unsigned id = (static_cast<unsigned>(data[1]) << 8) | data[2];
  std::uint32_t xcdr_version;
  bool big_endian;
  switch (id) {
    case 0x0000:
      xcdr_version = 1, big_endian = true;
      break;
    case 0x0001:
      xcdr_version = 1, big_endian = false;
      break;
    case 0x0006:
      xcdr_version = 2, big_endian = true;
      break;
    case 0x0007:
      xcdr_version = 2, big_endian = false;
      break;
    default:
      return 0;  // Cyclone drops any other encoding before deserializing
  }
  const bool bswap = big_endian != (DDSRT_ENDIAN == DDSRT_BIG_ENDIAN);
  // The body in an 8-byte aligned buffer of its own (normalising byte-swaps it in place).
  const std::uint32_t body_size = static_cast<std::uint32_t>(size - 5);
  std::vector<std::uint64_t> body((body_size + 7) / 8 + 1);
  if (body_size > 0) std::memcpy(body.data(), data + 5, body_size);
  const dds_topic_descriptor_t& desc = *kTypes[type];
  std::uint32_t offset = 0;
  if (dds_stream_normalize_data(reinterpret_cast<char*>(body.data()), &offset, body_size, bswap,
                                xcdr_version, desc.m_ops) == nullptr) {
    return 0;  // Cyclone rejects the sample: the component never sees it
  }
  std::vector<std::uint64_t> sample((desc.m_size + 7) / 8 + 1, 0);
  dds_istream_t is;
  dds_istream_init(&is, body_size, body.data(), xcdr_version);
  dds_stream_read(&is, reinterpret_cast<char*>(sample.data()), desc.m_ops);
  dds_istream_fini(&is);
  Use(type, sample.data());
  dds_stream_free_sample(sample.data(), desc.m_ops);
  return 0;
}
