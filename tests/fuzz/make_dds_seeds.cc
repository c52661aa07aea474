// Writes the dds_sample target's seed corpus (corpus/dds_sample): one sample of each wire type
// as Cyclone serializes it (dds_stream_write), in plain CDR and CDR2, little-endian, in the
// target's input layout: type byte, encapsulation identifier and options, body. A frame and
// two work items carry a small pipe cloud; the other types are the conversions of core
// defaults. Built only with ETDE_FUZZ; run `build-fuzz/bin/fuzz_make_dds_seeds DIR`.
#include <dds/ddsi/ddsi_cdrstream.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "etde/dds/convert.h"
#include "etde_msgs.h"

namespace {

std::vector<float> PipeCloud(int n) {
  std::vector<float> xyzi;
  for (int i = 0; i < n; ++i) {
    const float a = 6.2831853f * static_cast<float>(i) / static_cast<float>(n);
    xyzi.insert(xyzi.end(), {1.0f + 0.05f * static_cast<float>(i % 5), 0.24f * std::cos(a),
                             0.24f * std::sin(a), 100.0f});
  }
  return xyzi;
}

void Write(const std::filesystem::path& dir, const std::string& name, unsigned char type,
           const void* sample, const dds_topic_descriptor_t& desc) {
  for (std::uint32_t xcdr : {1u, 2u}) {
    dds_ostream_t os;
    dds_ostream_init(&os, 0, xcdr);
    dds_stream_write(&os, static_cast<const char*>(sample), desc.m_ops);
    const unsigned char head[5] = {type, 0x00, static_cast<unsigned char>(xcdr == 1 ? 0x01 : 0x07),
                                   0x00, 0x00};
    const std::filesystem::path file = dir / (name + (xcdr == 1 ? ".cdr" : ".cdr2"));
    std::FILE* f = std::fopen(file.c_str(), "wb");
    if (f == nullptr) {
      std::perror(file.c_str());
      std::exit(1);
    }
    std::fwrite(head, 1, sizeof head, f);
    std::fwrite(os.m_buffer, 1, os.m_index, f);
    std::fclose(f);
    dds_ostream_fini(&os);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\nwrites the dds_sample fuzz seeds into DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);

  std::vector<float> frame_points = PipeCloud(24);
  etde_msg_PointCloudFrame frame{};
  std::snprintf(frame.sensor_id, sizeof frame.sensor_id, "sim");
  frame.frame_index = 3;
  frame.odometer_m = 1.5;
  frame.gravity = {0.0, 0.0, 1.0};
  frame.width = 6;
  frame.height = 4;
  frame.xyzi = {static_cast<std::uint32_t>(frame_points.size()),
                static_cast<std::uint32_t>(frame_points.size()), frame_points.data(), false};
  Write(dir, "frame", 0, &frame, etde_msg_PointCloudFrame_desc);

  std::vector<float> item_points = PipeCloud(16);
  etde_msg_ElbowWorkItem elbow_item{};
  elbow_item.header.frame_index = 3;
  elbow_item.header.pose_ok = true;
  elbow_item.header.pipe = {0.48, 0.48, 0.0};
  elbow_item.xyzi = {static_cast<std::uint32_t>(item_points.size()),
                     static_cast<std::uint32_t>(item_points.size()), item_points.data(), false};
  Write(dir, "elbow_work_item", 1, &elbow_item, etde_msg_ElbowWorkItem_desc);
  etde_msg_TeeWorkItem tee_item{};
  tee_item.header = elbow_item.header;
  tee_item.xyzi = elbow_item.xyzi;
  Write(dir, "tee_work_item", 2, &tee_item, etde_msg_TeeWorkItem_desc);

  etde_msg_PoseEstimate pose{};
  etde::dds::PoseToWire(etde::PoseResult{}, pose.result);
  Write(dir, "pose_estimate", 3, &pose, etde_msg_PoseEstimate_desc);
  etde_msg_ElbowEstimate elbow{};
  etde::dds::ElbowToWire(etde::ElbowEstimate{}, elbow);
  Write(dir, "elbow_estimate", 4, &elbow, etde_msg_ElbowEstimate_desc);
  etde_msg_TeeEstimate tee{};
  etde::dds::TeeToWire(etde::TeeEstimate{}, tee);
  Write(dir, "tee_estimate", 5, &tee, etde_msg_TeeEstimate_desc);
  etde_msg_FrameReport report{};
  etde::dds::ReportToWire(etde::FrameReport{}, report);
  Write(dir, "frame_report", 6, &report, etde_msg_FrameReport_desc);
  etde::FeatureTracks tracks;
  tracks.count = 2;
  tracks.tracks[1].kind = etde::TrackKind::kTee;
  etde::dds::WireTrackStorage storage{};
  etde_msg_FeatureTracks wire_tracks{};
  etde::dds::TracksToWire(tracks, storage, wire_tracks);
  Write(dir, "feature_tracks", 7, &wire_tracks, etde_msg_FeatureTracks_desc);
  etde::PreviewCloud preview;
  preview.points = {{1.0f, 0.1f, 0.2f, 5.0f}, {1.2f, -0.1f, 0.2f, 6.0f}};
  etde_msg_PreviewCloud wire_preview{};
  etde::dds::PreviewToWire(preview, 0, wire_preview);
  Write(dir, "preview", 8, &wire_preview, etde_msg_PreviewCloud_desc);
  etde_msg_Health health{};
  std::snprintf(health.component, sizeof health.component, "pose");
  std::snprintf(health.detail, sizeof health.detail, "running");
  health.frame_rate_hz = 30.0;
  Write(dir, "health", 9, &health, etde_msg_Health_desc);
  return 0;
}
