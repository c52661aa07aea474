// Cyclone's own counters of one writer (dds_create_statistics): bytes retransmitted, how often
// and how long dds_write was throttled by the writer history cache's high-water mark. They tell
// a latency tail caused by lost fragments or WHC throttling from one caused by scheduling
// (deploy/README.md, "Latency on a busy machine").
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>

namespace etde::dds {

struct WriterStats {
  bool available = false;  // false when Cyclone offers no statistics for the entity
  std::uint64_t rexmit_bytes = 0;
  std::uint32_t throttle_count = 0;
  std::uint64_t time_throttle_ns = 0;
  // Not printed: Cyclone 0.10 adds the time since start-up whenever it leaves a retransmit
  // state it never recorded entering (ddsi_writer_clear_retransmitting), so it is meaningless.
  std::uint64_t time_rexmit_ns = 0;
};

WriterStats ReadWriterStats(dds_entity_t writer);

// One line for the component logs, "rexmit_bytes=N throttle_count=N time_throttle_ms=X".
std::string FormatWriterStats(const WriterStats& stats);

}  // namespace etde::dds
