// etde-fastdds: an eProsima Fast DDS client of the etde topics, as a surface station or a
// neighbouring system running another vendor's DDS would be (tests/interop; deploy/README.md,
// "Third-party DDS participants"). Its own executable: Fast DDS is never a dependency of the
// components.
//   subscribe  takes etde/report and etde/health and writes each sample as a JSON line
//   publish    replays a recording on etde/frame, as etde-camera --recording does
// Discovery on one machine needs deploy/fastdds-loopback.xml (--profile): unicast to
// 127.0.0.1 over enough participant indices to find every Cyclone participant.
#include <CLI/CLI.hpp>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>

#include "etde/dds/clock.h"
#include "etde/dds/convert.h"
#include "etde/dds/health_json.h"
#include "etde/dds/options.h"
#include "etde/dds/qos.h"
#include "etde/dds/signals.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"
#include "etde/io/recording.h"
#include "etde/offline/report_json.h"
#include "fastdds_wire.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using etde::dds::Topic;
using etde::interop::QosChoice;
using Json = nlohmann::ordered_json;
const eprosima::fastrtps::types::ReturnCode_t kOk =
    eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;

// A Fast DDS call that failed (exit 1).
class FastDdsError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <typename T>
T* Require(T* entity, const std::string& what) {
  if (entity == nullptr) throw FastDdsError(what + " failed (Fast DDS logs the reason above)");
  return entity;
}

struct ProbeOptions {
  std::string profile;
  // subscribe
  std::string reports_path, health_path;
  double duration_s = 0;
  // publish
  std::string recording;
  double rate_hz = 0;
  std::string qos = "etde";
  int wait_readers = 1;
  double wait_timeout_s = 30;
  double hold_s = 0;
};

// One Fast DDS participant from the XML profile, with the etde topics it uses; deletes every
// entity it made on destruction.
class FastDdsParticipant {
 public:
  FastDdsParticipant(int domain, const std::string& profile) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(profile) != kOk) {
      throw etde::io::ConfigError("--profile " + profile +
                                  ": not a Fast DDS XML profile file (see deploy/)");
    }
    participant_ = Require(factory->create_participant_with_profile(domain, "etde_loopback"),
                           "creating the Fast DDS participant (profile etde_loopback)");
    std::fprintf(stderr, "etde-fastdds: participant up (domain %d, profile %s)\n", domain,
                 profile.c_str());
  }
  ~FastDdsParticipant() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  FastDdsParticipant(const FastDdsParticipant&) = delete;
  FastDdsParticipant& operator=(const FastDdsParticipant&) = delete;

  fdds::DataReader* CreateReader(Topic topic, fdds::TopicDataType* type,
                                 const fdds::DataReaderQos& qos) {
    if (subscriber_ == nullptr) {
      subscriber_ = Require(participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT),
                            "creating a subscriber");
    }
    return Require(subscriber_->create_datareader(TopicOf(topic, type), qos),
                   "creating a reader for " + std::string(etde::dds::QosOf(topic).name));
  }
  fdds::DataWriter* CreateWriter(Topic topic, fdds::TopicDataType* type,
                                 const fdds::DataWriterQos& qos) {
    if (publisher_ == nullptr) {
      publisher_ = Require(participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT),
                           "creating a publisher");
    }
    return Require(publisher_->create_datawriter(TopicOf(topic, type), qos),
                   "creating a writer for " + std::string(etde::dds::QosOf(topic).name));
  }

 private:
  // Registers `type` (its name is the IDL's fully scoped name, as Cyclone's) and makes the topic.
  fdds::Topic* TopicOf(Topic topic, fdds::TopicDataType* type) {
    const etde::dds::TopicQos& q = etde::dds::QosOf(topic);
    fdds::TypeSupport support(type);
    if (support.get_type_name() != std::string(q.type)) {
      throw FastDdsError("fastddsgen named the type " + support.get_type_name() + ", not " +
                         std::string(q.type));
    }
    support.register_type(participant_);
    return Require(participant_->create_topic(std::string(q.name), support.get_type_name(),
                                              fdds::TOPIC_QOS_DEFAULT),
                   "creating topic " + std::string(q.name));
  }

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
};

// Logs a change in how many remote endpoints matched, and refusals for incompatible QoS (Fast
// DDS's own view: the etde side counts them in its health).
class MatchLog {
 public:
  MatchLog(std::string topic, bool is_reader) : topic_(std::move(topic)), is_reader_(is_reader) {}
  void Poll(fdds::DataReader* reader) {
    fdds::SubscriptionMatchedStatus m;
    reader->get_subscription_matched_status(m);
    fdds::RequestedIncompatibleQosStatus q;
    reader->get_requested_incompatible_qos_status(q);
    Report(m.current_count, q.total_count, q.last_policy_id);
  }
  void Poll(fdds::DataWriter* writer) {
    fdds::PublicationMatchedStatus m;
    writer->get_publication_matched_status(m);
    fdds::OfferedIncompatibleQosStatus q;
    writer->get_offered_incompatible_qos_status(q);
    Report(m.current_count, q.total_count, q.last_policy_id);
  }
  int matched() const { return matched_; }

 private:
  void Report(int matched, int refused, std::uint32_t policy) {
    if (matched != matched_) {
      std::fprintf(stderr, "etde-fastdds: matched %s %s=%d\n", topic_.c_str(),
                   is_reader_ ? "writers" : "readers", matched);
      matched_ = matched;
    }
    if (refused != refused_) {
      std::fprintf(stderr, "etde-fastdds: %s %s: incompatible QoS %s (policy %u), total %d\n",
                   topic_.c_str(), is_reader_ ? "reader" : "writer",
                   std::string(etde::dds::QosPolicyName(static_cast<int>(policy))).c_str(), policy,
                   refused);
      refused_ = refused;
    }
  }
  std::string topic_;
  bool is_reader_;
  int matched_ = 0, refused_ = 0;
};

std::ofstream OpenOutput(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw etde::io::IoError(path + ": cannot write");
  return out;
}

int RunSubscribe(const etde::dds::CommonOptions& common, const ProbeOptions& o) {
  const double period_s = etde::dds::FramePeriod(common.LoadParams());
  std::ofstream reports_out = OpenOutput(o.reports_path);
  std::ofstream health_out = OpenOutput(o.health_path);
  etde::dds::InstallStopHandlers();
  FastDdsParticipant participant(std::max(common.Domain(), 0), o.profile);
  fdds::DataReader* reports = participant.CreateReader(
      Topic::kReport, new etde::msg::FrameReportPubSubType(),
      etde::interop::FastDdsReaderQos(Topic::kReport, period_s, QosChoice::kEtde));
  // History depth is not requested-vs-offered: a deeper reader history matches the same writers
  // and loses no sample of a component that publishes twice between two takes.
  fdds::DataReaderQos health_qos =
      etde::interop::FastDdsReaderQos(Topic::kHealth, period_s, QosChoice::kEtde);
  health_qos.history().depth = 64;
  fdds::DataReader* health =
      participant.CreateReader(Topic::kHealth, new etde::msg::HealthPubSubType(), health_qos);
  MatchLog report_log("etde/report", true), health_log("etde/health", true);

  etde::msg::FrameReport report;
  etde::msg::Health health_sample;
  etde_msg_FrameReport report_c{};
  etde_msg_Health health_c{};
  fdds::SampleInfo info;
  std::uint64_t n_reports = 0, n_health = 0;
  const std::int64_t start_ns = etde::dds::MonotonicNs();
  while (!etde::dds::StopRequested()) {
    if (o.duration_s > 0 &&
        static_cast<double>(etde::dds::MonotonicNs() - start_ns) * 1e-9 >= o.duration_s) {
      break;
    }
    report_log.Poll(reports);
    health_log.Poll(health);
    bool any = false;
    while (reports->take_next_sample(&report, &info) == kOk) {
      any = true;
      if (!info.valid_data) continue;
      etde::interop::ToCyclone(report, report_c);
      const etde::FrameReport r = etde::dds::ReportFromWire(report_c);
      const Json line = {{"publish_ns", report_c.publish_ns},
                         {"report_ns", report_c.report_ns},
                         {"degraded", r.degraded},
                         {"report", etde::offline::ReportToJson(r)}};
      reports_out << line.dump() << '\n' << std::flush;
      ++n_reports;
    }
    while (health->take_next_sample(&health_sample, &info) == kOk) {
      any = true;
      if (!info.valid_data) continue;
      etde::interop::ToCyclone(health_sample, health_c);
      health_out << etde::dds::HealthToJson(health_c).dump() << '\n' << std::flush;
      ++n_health;
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::fprintf(stderr, "etde-fastdds: received %llu reports, %llu health samples\n",
               static_cast<unsigned long long>(n_reports),
               static_cast<unsigned long long>(n_health));
  return etde::io::kExitOk;
}

QosChoice ParseQosChoice(const std::string& s) {
  if (s == "etde") return QosChoice::kEtde;
  if (s == "no-deadline") return QosChoice::kNoDeadline;
  if (s == "default") return QosChoice::kDefault;
  throw etde::io::ConfigError("--qos '" + s + "': give etde, no-deadline or default");
}

int RunPublish(const etde::dds::CommonOptions& common, const ProbeOptions& o) {
  const etde::Params params = common.LoadParams();
  const double period_s = etde::dds::FramePeriod(params);
  const QosChoice choice = ParseQosChoice(o.qos);
  const double rate = o.rate_hz > 0 ? o.rate_hz : params.camera.rate_hz;
  etde::io::RecordingReader recording(o.recording);
  if (recording.size() == 0) throw etde::io::IoError(o.recording + ": no frames");
  etde::dds::InstallStopHandlers();
  FastDdsParticipant participant(std::max(common.Domain(), 0), o.profile);
  fdds::DataWriter* writer =
      participant.CreateWriter(Topic::kFrame, new etde::msg::PointCloudFramePubSubType(),
                               etde::interop::FastDdsWriterQos(Topic::kFrame, period_s, choice));
  // The tests time "refused and shown in health" from here (CLOCK_REALTIME, as health stamps).
  std::fprintf(stderr, "etde-fastdds: created etde/frame writer (qos %s) realtime_ns=%lld\n",
               o.qos.c_str(), static_cast<long long>(etde::dds::RealtimeNs()));
  MatchLog log("etde/frame", false);

  const auto until = etde::dds::MonotonicNs() + static_cast<std::int64_t>(o.wait_timeout_s * 1e9);
  while (!etde::dds::StopRequested() && o.wait_readers > 0) {
    log.Poll(writer);
    if (log.matched() >= o.wait_readers) break;
    if (etde::dds::MonotonicNs() >= until) {
      std::fprintf(stderr,
                   "etde-fastdds: warning: %d reader(s) did not match within %.0f s; publishing "
                   "anyway\n",
                   o.wait_readers, o.wait_timeout_s);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // The writer sees a match as soon as it has discovered the reader, which may not have
  // discovered the writer yet: a volatile reader does not get a sample written in between
  // (a full first frame was lost that way). Let the other side catch up.
  if (log.matched() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(500));

  etde::Frame frame;
  etde_msg_PointCloudFrame frame_c{};
  etde::msg::PointCloudFrame frame_fast;
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  const std::int64_t start_ns = etde::dds::MonotonicNs();
  std::size_t published = 0;
  for (std::size_t i = 0; i < recording.size() && !etde::dds::StopRequested(); ++i) {
    etde::dds::SleepUntilMonotonicNs(start_ns + static_cast<std::int64_t>(i) * period_ns);
    recording.Read(i, frame);
    etde::dds::FrameToWire(frame, "fastdds", etde::dds::RealtimeNs(), frame_c);
    etde::interop::ToFastDds(frame_c, frame_fast);
    if (!writer->write(&frame_fast)) throw FastDdsError("writing frame " + std::to_string(i));
    ++published;
    log.Poll(writer);
  }
  // Reliable readers get the last frames before the writer goes away.
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  std::fprintf(stderr, "etde-fastdds: published %zu frames at %.2f Hz\n", published, rate);
  const std::int64_t hold_until =
      etde::dds::MonotonicNs() + static_cast<std::int64_t>(o.hold_s * 1e9);
  while (!etde::dds::StopRequested() && etde::dds::MonotonicNs() < hold_until) {
    log.Poll(writer);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return etde::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-fastdds: an eProsima Fast DDS client of the etde topics (interop tests, and an\n"
      "example of a third-party participant). 'subscribe' writes etde/report and etde/health\n"
      "as JSON Lines; 'publish' replays a recording on etde/frame."};
  app.require_subcommand(1);
  app.fallthrough();
  etde::dds::CommonOptions common;
  etde::dds::AddCommonOptions(app, common);
  ProbeOptions o;
  app.add_option("--profile", o.profile, "Fast DDS XML profile (deploy/fastdds-loopback.xml)")
      ->required()
      ->check(CLI::ExistingFile);

  CLI::App* sub = app.add_subcommand("subscribe", "write etde/report and etde/health as JSON");
  sub->add_option("--reports", o.reports_path,
                  "reports, one JSON line each: publish_ns, report_ns, degraded and the report in "
                  "the offline-results format")
      ->required();
  sub->add_option("--health", o.health_path, "health samples, one JSON line each")->required();
  sub->add_option("--duration", o.duration_s, "stop after S seconds (default: at SIGTERM)");

  CLI::App* pub = app.add_subcommand("publish", "replay a recording on etde/frame");
  pub->add_option("--recording", o.recording, "recording directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  pub->add_option("--rate", o.rate_hz, "frames per second (default: camera.rate_hz)");
  pub->add_option("--qos", o.qos,
                  "writer QoS: etde (the table's; default), no-deadline (the table's without a "
                  "deadline), default (Fast DDS's defaults)");
  pub->add_option("--wait-readers", o.wait_readers,
                  "wait for N frame readers before publishing (default 1; 0: do not wait)");
  pub->add_option("--wait-timeout", o.wait_timeout_s, "seconds to wait for them (default 30)");
  pub->add_option("--hold", o.hold_s, "seconds to keep the writer after the last frame");

  if (const auto rc = etde::io::ParseCommandLine(app, argc, argv)) return *rc;
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);  // only --profile, never a stray file in the cwd
  return etde::io::RunReportingErrors("etde-fastdds", [&] {
    if (common.print_qos) {
      etde::dds::PrintQosTable(etde::dds::FramePeriod(common.LoadParams()));
      return 0;
    }
    return sub->parsed() ? RunSubscribe(common, o) : RunPublish(common, o);
  });
}
