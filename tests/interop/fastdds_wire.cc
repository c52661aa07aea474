#include "fastdds_wire.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace etde::interop {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

template <std::size_t N, typename FixedString>
void CopyString(char (&dst)[N], const FixedString& src) {
  std::snprintf(dst, N, "%s", src.c_str());
}

void ToCyclone(const etde::msg::PoseResult& in, etde_msg_PoseResult& out) {
  out.status = static_cast<etde_msg_PoseStatus>(in.status());
  const etde::msg::PipePose& p = in.pose();
  out.pose = {p.d_max(), p.d_min(), p.roll(), p.pitch(),
              p.yaw(),   p.dy(),    p.dz(),   p.ovality_angle()};
  out.num_sampled = in.num_sampled();
  out.num_inliers = in.num_inliers();
  out.iterations = in.iterations();
  out.rms_residual_m = in.rms_residual_m();
}

// ElbowEstimate and TeeEstimate have the same members.
template <typename FastDdsEstimate, typename CycloneEstimate>
void CopyEstimate(const FastDdsEstimate& in, CycloneEstimate& out) {
  out.frame_index = in.frame_index();
  out.publish_ns = in.publish_ns();
  out.detected = in.detected();
  out.coverage = {in.coverage().inner_occupied(), in.coverage().outer_occupied()};
  out.theta_known = in.theta_known();
  out.theta = in.theta();
  out.radius_known = in.radius_known();
  out.radius = in.radius();
  out.distance_known = in.distance_known();
  out.distance = in.distance();
  out.length_known = in.length_known();
  out.length = in.length();
  out.processing_s = in.processing_s();
}

Duration_t Seconds(double s) {
  return s > 0 ? Duration_t(static_cast<long double>(s)) : eprosima::fastrtps::c_TimeInfinite;
}

// The table's values for one endpoint (writer or reader QoS share these policy members).
template <typename EndpointQos>
void ApplyTable(dds::Topic topic, double frame_period_s, QosChoice choice, EndpointQos& qos) {
  if (choice == QosChoice::kDefault) return;
  const dds::TopicQos& t = dds::QosOf(topic);
  qos.reliability().kind = t.reliability == dds::Reliability::kReliable
                               ? fdds::RELIABLE_RELIABILITY_QOS
                               : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = t.history_depth;
  qos.durability().kind = t.durability == dds::Durability::kVolatile
                              ? fdds::VOLATILE_DURABILITY_QOS
                              : fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = Seconds(t.liveliness_lease_s);
  // Fast DDS asserts automatic liveliness at this period (its default is never).
  qos.liveliness().announcement_period = Seconds(0.5 * t.liveliness_lease_s);
  qos.deadline().period = choice == QosChoice::kNoDeadline
                              ? eprosima::fastrtps::c_TimeInfinite
                              : Seconds(dds::DeadlineSeconds(topic, frame_period_s));
}

}  // namespace

void ToCyclone(const etde::msg::FrameReport& in, etde_msg_FrameReport& out) {
  out.frame_index = in.frame_index();
  out.stamp_ns = in.stamp_ns();
  out.has_stamp = in.has_stamp();
  out.publish_ns = in.publish_ns();
  out.report_ns = in.report_ns();
  out.odometer_m = in.odometer_m();
  out.pipe_type = static_cast<etde_msg_PipeType>(in.pipe_type());
  ToCyclone(in.pose(), out.pose);
  out.pose_held = in.pose_held();
  out.elbow_present = in.elbow_present();
  CopyEstimate(in.elbow(), out.elbow);
  out.tee_present = in.tee_present();
  CopyEstimate(in.tee(), out.tee);
  out.degraded = in.degraded();
  const auto& b = in.bend();
  out.bend.state = static_cast<etde_msg_BendState>(b.state());
  out.bend.start_distance_known = b.start_distance_known();
  out.bend.start_distance = b.start_distance();
  out.bend.arc_known = b.arc_known();
  out.bend.arc = b.arc();
  out.bend.remaining_known = b.remaining_known();
  out.bend.remaining = b.remaining();
  out.bend.theta_known = b.theta_known();
  out.bend.theta = b.theta();
  out.bend.radius_known = b.radius_known();
  out.bend.radius = b.radius();
  out.bend.length_known = b.length_known();
  out.bend.length = b.length();
}

void ToCyclone(const etde::msg::Health& in, etde_msg_Health& out) {
  CopyString(out.component, in.component());
  out.stamp_ns = in.stamp_ns();
  out.state = static_cast<etde_msg_ComponentState>(in.state());
  CopyString(out.detail, in.detail());
  out.frame_rate_hz = in.frame_rate_hz();
  out.processing_p50_s = in.processing_p50_s();
  out.processing_p99_s = in.processing_p99_s();
  out.processing_max_s = in.processing_max_s();
  out.processed = in.processed();
  out.deadline_missed = in.deadline_missed();
  out.liveliness_lost = in.liveliness_lost();
  out.dropped = in.dropped();
  out.rejected = in.rejected();
  out.late = in.late();
  out.degraded_reports = in.degraded_reports();
  out.requested_incompatible_qos = in.requested_incompatible_qos();
  out.offered_incompatible_qos = in.offered_incompatible_qos();
  out.last_incompatible_policy = in.last_incompatible_policy();
}

void ToFastDds(const etde_msg_PointCloudFrame& in, etde::msg::PointCloudFrame& out) {
  out.sensor_id(in.sensor_id);
  out.frame_index(in.frame_index);
  out.stamp_ns(in.stamp_ns);
  out.has_stamp(in.has_stamp);
  out.publish_ns(in.publish_ns);
  out.odometer_m(in.odometer_m);
  out.gravity().x(in.gravity.x);
  out.gravity().y(in.gravity.y);
  out.gravity().z(in.gravity.z);
  out.width(in.width);
  out.height(in.height);
  out.xyzi().resize(in.xyzi._length);
  std::copy_n(in.xyzi._buffer, in.xyzi._length, out.xyzi().data());
}

fdds::DataWriterQos FastDdsWriterQos(dds::Topic topic, double frame_period_s, QosChoice choice) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  ApplyTable(topic, frame_period_s, choice, qos);
  if (choice != QosChoice::kDefault) {
    // Fast DDS follows every fragment of a large sample with a heartbeat. The first heartbeat a
    // Cyclone volatile reader gets from a writer sets where it starts (everything up to the
    // heartbeat's last sequence number counts as history), so a first frame still being
    // reassembled was dropped in about one run of six. Heartbeats of their own, every 100 ms
    // (well inside the 2.5 T deadline), come after a frame's fragments and still repair losses.
    qos.reliable_writer_qos().disable_heartbeat_piggyback = true;
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  }
  return qos;
}

fdds::DataReaderQos FastDdsReaderQos(dds::Topic topic, double frame_period_s, QosChoice choice) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  ApplyTable(topic, frame_period_s, choice, qos);
  return qos;
}

}  // namespace etde::interop
