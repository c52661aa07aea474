#include "etde/dds/writer_stats.h"

#include <dds/ddsc/dds_statistics.h>

#include <cstdio>

namespace etde::dds {

WriterStats ReadWriterStats(dds_entity_t writer) {
  WriterStats s;
  dds_statistics* stat = dds_create_statistics(writer);
  if (stat == nullptr) return s;
  if (dds_refresh_statistics(stat) == DDS_RETCODE_OK) {
    const auto u64 = [&](const char* name, std::uint64_t& out) {
      if (const dds_stat_keyvalue* kv = dds_lookup_statistic(stat, name);
          kv != nullptr && kv->kind == DDS_STAT_KIND_UINT64) {
        out = kv->u.u64;
      }
    };
    u64("rexmit_bytes", s.rexmit_bytes);
    u64("time_throttle", s.time_throttle_ns);
    u64("time_rexmit", s.time_rexmit_ns);
    if (const dds_stat_keyvalue* kv = dds_lookup_statistic(stat, "throttle_count");
        kv != nullptr && kv->kind == DDS_STAT_KIND_UINT32) {
      s.throttle_count = kv->u.u32;
    }
    s.available = true;
  }
  dds_delete_statistics(stat);
  return s;
}

std::string FormatWriterStats(const WriterStats& s) {
  if (!s.available) return "statistics unavailable";
  char line[128];
  std::snprintf(line, sizeof line, "rexmit_bytes=%llu throttle_count=%u time_throttle_ms=%.1f",
                static_cast<unsigned long long>(s.rexmit_bytes), s.throttle_count,
                static_cast<double>(s.time_throttle_ns) * 1e-6);
  return line;
}

}  // namespace etde::dds
