// An MCAP recording of the Foxglove channels (channels.h), written by etde-offline --mcap and
// etde-monitor --record: every schema and channel of Channels() is registered when the file is
// opened (so a recording always lists all six, with or without messages), and each call writes
// the messages one input gives. Log times are the caller's: frame time offline, receipt time
// (CLOCK_REALTIME) live; the publish time is the log time.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "etde/foxglove/channels.h"
#include "etde/foxglove/mcap_writer.h"

namespace etde::foxglove {

class Recording {
 public:
  // Opens path.partial (McapWriter). Throws io::IoError.
  explicit Recording(const std::filesystem::path& path, McapOptions options = {});

  // A fused report: the messages EmitReport gives (report, scene, transform when trusted).
  void WriteReport(const FrameReport& report, const FeatureTracks& tracks,
                   std::uint64_t log_time_ns);
  // /etde/tracks.
  void WriteTracks(const FeatureTracks& tracks, std::uint64_t log_time_ns);
  // /etde/preview.
  void WritePreview(const PreviewCloud& preview, std::uint64_t log_time_ns);
  // /etde/health: the latest health of every component (EncodeHealth).
  void WriteHealth(const std::vector<nlohmann::ordered_json>& components,
                   std::uint64_t log_time_ns);
  // Any channel's message, already encoded (what the Write* calls above do after encoding).
  void Write(Channel channel, std::uint64_t log_time_ns, const std::string& data);
  // Completes the file and renames it into place (McapWriter::Close).
  void Close() { writer_.Close(); }

  const McapWriter& writer() const { return writer_; }

 private:
  McapWriter writer_;
  std::array<std::uint16_t, kChannelCount> channel_ids_{};
};

}  // namespace etde::foxglove
