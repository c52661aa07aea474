#include "etde/dds/participant.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "etde/dds/scheduling.h"
#include "etde/dds/signals.h"
#include "etde_msgs.h"

namespace etde::dds {
namespace {

const dds_topic_descriptor_t* DescriptorOf(Topic topic) {
  switch (topic) {
    case Topic::kFrame:
      return &etde_msg_PointCloudFrame_desc;
    case Topic::kPose:
      return &etde_msg_PoseEstimate_desc;
    case Topic::kElbowWork:
      return &etde_msg_ElbowWorkItem_desc;
    case Topic::kTeeWork:
      return &etde_msg_TeeWorkItem_desc;
    case Topic::kElbowEstimate:
      return &etde_msg_ElbowEstimate_desc;
    case Topic::kTeeEstimate:
      return &etde_msg_TeeEstimate_desc;
    case Topic::kReport:
      return &etde_msg_FrameReport_desc;
    case Topic::kHealth:
      return &etde_msg_Health_desc;
    case Topic::kFeature:
      return &etde_msg_FeatureTracks_desc;
    case Topic::kPreview:
      return &etde_msg_PreviewCloud_desc;
    case Topic::kFrameShm:
      return &etde_msg_PointCloudFrameShm_desc;
  }
  return nullptr;
}

}  // namespace

dds_return_t Check(dds_return_t rc, std::string_view what) {
  if (rc < 0) {
    throw DdsError(std::string(what) + ": " + dds_strretcode(rc) +
                   " (check CYCLONEDDS_URI and the domain id; deploy/README.md)");
  }
  return rc;
}

Participant::Participant(int domain, double frame_period_s) : frame_period_s_(frame_period_s) {
  // Before any frame flows: frame-sized buffers are then reused, not re-faulted (scheduling.h).
  RetainFreedMemory();
  transport_ = ChooseTransport();  // before Cyclone reads CYCLONEDDS_URI
  if (!transport_.warning.empty())
    std::fprintf(stderr, "warning: %s\n", transport_.warning.c_str());
  participant_ = dds_create_participant(
      domain < 0 ? DDS_DOMAIN_DEFAULT : static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  Check(participant_, "creating the DDS participant");
}

Participant::~Participant() {
  if (participant_ > 0) dds_delete(participant_);
}

dds_entity_t Participant::TopicOf(Topic topic) {
  dds_entity_t& t = topics_[static_cast<int>(topic)];
  if (t == 0) {
    dds_qos_t* qos = MakeQos(topic, frame_period_s_);
    const std::string name(QosOf(topic).name);
    t = dds_create_topic(participant_, DescriptorOf(topic), name.c_str(), qos, nullptr);
    dds_delete_qos(qos);
    Check(t, "creating topic " + name);
  }
  return t;
}

dds_entity_t Participant::CreateReader(Topic topic) {
  dds_qos_t* qos = MakeQos(topic, frame_period_s_);
  const dds_entity_t r = dds_create_reader(participant_, TopicOf(topic), qos, nullptr);
  dds_delete_qos(qos);
  Check(r, "creating a reader for " + std::string(QosOf(topic).name));
  endpoints_.push_back({r, topic, true});
  return r;
}

dds_entity_t Participant::CreateWriter(Topic topic) {
  return CreateWriterWithQos(topic, MakeQos(topic, frame_period_s_));
}

dds_entity_t Participant::CreateNetworkWriter(Topic topic) {
  dds_qos_t* qos = MakeQos(topic, frame_period_s_);
  // Not RxO, so it matches exactly the readers the table's writer matches; Cyclone's
  // dds_writer_support_shm refuses shared memory to any writer that ignores local readers.
  dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
  return CreateWriterWithQos(topic, qos);
}

dds_entity_t Participant::CreateWriterWithQos(Topic topic, dds_qos_t* qos) {
  const dds_entity_t w = dds_create_writer(participant_, TopicOf(topic), qos, nullptr);
  dds_delete_qos(qos);
  Check(w, "creating a writer for " + std::string(QosOf(topic).name));
  endpoints_.push_back({w, topic, false});
  return w;
}

bool WaitForReaders(dds_entity_t writer, int count, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!StopRequested()) {
    dds_publication_matched_status_t st;
    Check(dds_get_publication_matched_status(writer, &st), "reading publication-matched status");
    if (static_cast<int>(st.current_count) >= count) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace etde::dds
