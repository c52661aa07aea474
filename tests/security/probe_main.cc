// etde-security-probe: a DDS participant that tries what an intruder (or a misconfigured
// component) would try, with whatever identity its CYCLONEDDS_URI gives it, and prints one JSON
// object with what happened: whether the participant could be created, which remote
// participants and etde endpoints it discovered, how many etde/report, etde/health and
// etde/preview samples it received, and which writers it was allowed to create. Used by
// tests/security (the security of the etde system is tested from outside the components).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "etde/dds/clock.h"
#include "etde/dds/options.h"
#include "etde/dds/participant.h"
#include "etde/dds/qos.h"
#include "etde/dds/reader_waitset.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"
#include "etde_msgs.h"

namespace {

using namespace etde::dds;
using Json = nlohmann::ordered_json;

std::string GuidText(const dds_guid_t& g) {
  char buf[33];
  for (int i = 0; i < 16; ++i) std::snprintf(buf + 2 * i, 3, "%02x", g.v[i]);
  return buf;
}

const TopicQos* TopicByName(const std::string& name) {
  for (const TopicQos& q : kQosTable)
    if (q.name == name) return &q;
  return nullptr;
}

int RunProbe(const CommonOptions& common, double listen_s, const std::vector<std::string>& writes,
             const std::vector<std::string>& reads) {
  Json out = Json::object();
  const etde::Params params = common.LoadParams();
  std::optional<Participant> participant;
  try {
    participant.emplace(common.Domain(), FramePeriod(params));
  } catch (const DdsError& e) {
    out["participant"] = std::string("refused: ") + e.what();
    std::printf("%s\n", out.dump().c_str());
    return 0;
  }
  out["participant"] = "created";
  const dds_entity_t pp = participant->handle();
  dds_guid_t own;
  Check(dds_get_guid(pp, &own), "reading the participant's GUID");

  Json writers = Json::object();
  for (const std::string& name : writes) {
    const TopicQos* q = TopicByName(name);
    if (q == nullptr) throw etde::io::ConfigError("--try-write " + name + ": not an etde topic");
    try {
      participant->CreateWriter(q->topic);
      writers[name] = "created";
    } catch (const DdsError& e) {
      writers[name] = std::string("refused: ") + e.what();
    }
  }
  out["writers"] = writers;

  Json readers_json = Json::object();
  std::vector<dds_entity_t> readers;
  for (const std::string& name : reads) {
    const TopicQos* q = TopicByName(name);
    if (q == nullptr) throw etde::io::ConfigError("--read " + name + ": not an etde topic");
    try {
      readers.push_back(participant->CreateReader(q->topic));
      readers_json[name] = "created";
    } catch (const DdsError& e) {
      readers_json[name] = std::string("refused: ") + e.what();
    }
  }
  out["readers"] = readers_json;

  const dds_entity_t participants_reader =
      Check(dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
            "reading DCPSParticipant");
  const dds_entity_t publications_reader =
      Check(dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
            "reading DCPSPublication");
  std::set<std::string> remote_participants, remote_publications;
  std::uint64_t samples = 0;
  const std::int64_t until = MonotonicNs() + static_cast<std::int64_t>(listen_s * 1e9);
  while (MonotonicNs() < until) {
    void* ptrs[16] = {};
    dds_sample_info_t infos[16];
    int n = dds_take(participants_reader, ptrs, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(ptrs[i]);
      if (infos[i].valid_data && std::memcmp(&p->key, &own, sizeof own) != 0)
        remote_participants.insert(GuidText(p->key));
    }
    if (n > 0) dds_return_loan(participants_reader, ptrs, n);
    n = dds_take(publications_reader, ptrs, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(ptrs[i]);
      if (infos[i].valid_data && std::memcmp(&e->participant_key, &own, sizeof own) != 0 &&
          std::strncmp(e->topic_name, "etde/", 5) == 0)
        remote_publications.insert(GuidText(e->key) + " " + e->topic_name);
    }
    if (n > 0) dds_return_loan(publications_reader, ptrs, n);
    for (const dds_entity_t r : readers) {
      void* sp[8] = {};
      dds_sample_info_t si[8];
      const int m = dds_take(r, sp, si, 8, 8);
      for (int i = 0; i < m; ++i) samples += si[i].valid_data;
      if (m > 0) dds_return_loan(r, sp, m);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::uint32_t matched = 0;
  for (const dds_entity_t r : readers) {
    dds_subscription_matched_status_t st;
    if (dds_get_subscription_matched_status(r, &st) == 0) matched += st.total_count;
  }
  out["remote_participants"] = remote_participants.size();
  Json pubs = Json::array();
  for (const std::string& p : remote_publications) pubs.push_back(p);
  out["remote_publications"] = pubs;
  out["matched_writers"] = matched;
  out["samples"] = samples;
  std::printf("%s\n", out.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-security-probe: joins the domain with CYCLONEDDS_URI's identity, tries to create\n"
      "writers (--try-write) and readers (--read) on etde topics, listens, and prints one JSON\n"
      "object: participant created or refused, remote participants and etde publications\n"
      "discovered, writers matched, samples received, each writer/reader created or refused."};
  CommonOptions common;
  AddCommonOptions(app, common);
  double listen_s = 3.0;
  std::vector<std::string> writes, reads;
  app.add_option("--listen", listen_s, "seconds to listen (default 3)");
  app.add_option("--try-write", writes, "etde topics to create a writer on, e.g. etde/report");
  app.add_option("--read", reads, "etde topics to read, e.g. etde/report etde/health");
  if (const auto rc = etde::io::ParseCommandLine(app, argc, argv)) return *rc;
  return etde::io::RunReportingErrors("etde-security-probe",
                                      [&] { return RunProbe(common, listen_s, writes, reads); });
}
