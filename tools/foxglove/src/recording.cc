#include "etde/foxglove/recording.h"

namespace etde::foxglove {

Recording::Recording(const std::filesystem::path& path, McapOptions options)
    : writer_(path, std::move(options)) {
  for (int i = 0; i < kChannelCount; ++i) {
    const ChannelSpec& c = Channels()[static_cast<std::size_t>(i)];
    const std::uint16_t schema = writer_.AddSchema(c.schema_name, c.schema_encoding, c.schema);
    channel_ids_[static_cast<std::size_t>(i)] = writer_.AddChannel(schema, c.topic, c.encoding);
  }
}

void Recording::Write(Channel channel, std::uint64_t log_time_ns, const std::string& data) {
  writer_.Write(channel_ids_[static_cast<std::size_t>(channel)], log_time_ns, log_time_ns, data);
}

void Recording::WriteReport(const FrameReport& report, const FeatureTracks& tracks,
                            std::uint64_t log_time_ns) {
  EmitReport(
      report, tracks, [](Channel) { return true; },
      [&](Channel channel, const std::string& data) { Write(channel, log_time_ns, data); });
}

void Recording::WriteTracks(const FeatureTracks& tracks, std::uint64_t log_time_ns) {
  Write(Channel::kTracks, log_time_ns, EncodeTracks(tracks));
}

void Recording::WritePreview(const PreviewCloud& preview, std::uint64_t log_time_ns) {
  Write(Channel::kPreview, log_time_ns, EncodePreview(preview));
}

void Recording::WriteHealth(const std::vector<nlohmann::ordered_json>& components,
                            std::uint64_t log_time_ns) {
  Write(Channel::kHealth, log_time_ns, EncodeHealth(components));
}

}  // namespace etde::foxglove
