#include "etde/dds/qos.h"

#include <cstdio>

namespace etde::dds {

const TopicQos& QosOf(Topic topic) {
  return kQosTable[static_cast<int>(topic)];
}

double DeadlineSeconds(Topic topic, double frame_period_s) {
  const TopicQos& q = QosOf(topic);
  if (q.deadline_periods > 0) return q.deadline_periods * frame_period_s;
  return q.deadline_fixed_s;
}

dds_qos_t* MakeQos(Topic topic, double frame_period_s) {
  const TopicQos& q = QosOf(topic);
  dds_qos_t* qos = dds_create_qos();
  if (q.reliability == Reliability::kReliable) {
    // A writer blocks at most this long when a reader's history is full (never on keep-last).
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.history_depth);
  const double deadline = DeadlineSeconds(topic, frame_period_s);
  dds_qset_deadline(qos, deadline > 0 ? static_cast<dds_duration_t>(deadline * 1e9) : DDS_INFINITY);
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC,
                      static_cast<dds_duration_t>(q.liveliness_lease_s * 1e9));
  dds_qset_durability(qos, q.durability == Durability::kVolatile ? DDS_DURABILITY_VOLATILE
                                                                 : DDS_DURABILITY_TRANSIENT_LOCAL);
  return qos;
}

void PrintQosTable(double frame_period_s) {
  std::printf("| topic | type | reliability | history | deadline | liveliness | durability |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const TopicQos& q : kQosTable) {
    const double d = DeadlineSeconds(q.topic, frame_period_s);
    char deadline[64];
    if (q.deadline_periods > 0) {
      std::snprintf(deadline, sizeof deadline, "%.1f T = %.0f ms", q.deadline_periods, d * 1e3);
    } else {
      std::snprintf(deadline, sizeof deadline, "%.1f s", d);
    }
    std::printf("| %.*s | %.*s | %s | keep-last %d | %s | automatic, lease %.1f s | %s |\n",
                static_cast<int>(q.name.size()), q.name.data(), static_cast<int>(q.type.size()),
                q.type.data(), q.reliability == Reliability::kReliable ? "reliable" : "best-effort",
                q.history_depth, deadline, q.liveliness_lease_s,
                q.durability == Durability::kVolatile ? "volatile" : "transient-local");
  }
}

}  // namespace etde::dds
