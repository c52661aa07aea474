// DDS Security of the etde system (issue 10), on loopback: the PKI of deploy/security/make-pki.sh
// and Cyclone's shipped plugins.
//  - a secured run gives the same reports as etde-offline, and its tether topics carry no
//    plaintext: bytes captured on `lo` (AF_PACKET) during the run never contain a report's
//    report_ns, while the on-board frames (open, by the measured choice) show their stamps;
//  - a participant without a valid certificate (none, self-signed, signed by another CA)
//    discovers no etde endpoint (no reader or writer: only the plaintext participant
//    announcements, SPDP, which the specification leaves unprotected) and receives nothing;
//  - the monitor's identity may not create a writer on etde/work/* or etde/report.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "etde/offline/report_json.h"
#include "harness.h"
#include "packet_capture.h"

namespace etde::dds::test {
namespace {

std::string Shell(const std::string& command, const std::string& log) {
  const int rc = std::system((command + " >" + log + " 2>&1").c_str());
  return rc == 0 ? std::string() : "'" + command + "' failed, see " + log;
}

// The PKIs of the suite: ours, one of another CA (same subjects), and a self-signed identity.
struct Pki {
  std::string dir, other, self_signed_fragment, error;
};
const Pki& SuitePki() {
  static const Pki pki = [] {
    Pki p;
    const std::string base = TempDir("security_pki");
    p.dir = base + "/pki";
    p.other = base + "/other-ca";
    const std::string script = SourceDir() + "/deploy/security/make-pki.sh";
    p.error = Shell(script + " " + p.dir, base + "/make-pki.log");
    if (p.error.empty()) p.error = Shell(script + " " + p.dir, base + "/make-pki-again.log");
    if (p.error.empty()) p.error = Shell(script + " " + p.other, base + "/make-pki-other.log");
    // A self-signed certificate with the monitor's subject, trusting itself, with our signed
    // governance and permissions (so only the identity is wrong).
    const std::string ss = base + "/self-signed";
    if (p.error.empty())
      p.error = Shell(
          "mkdir -p " + ss + " && openssl ecparam -name prime256v1 -genkey -noout -out " + ss +
              "/key.pem && openssl req -x509 -new -key " + ss +
              "/key.pem -sha256 -days 30 -subj /C=NO/O=etde/CN=monitor -out " + ss + "/cert.pem",
          base + "/self-signed.log");
    if (p.error.empty()) {
      std::ifstream in(p.dir + "/monitor/cyclonedds-security.xml");
      std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      auto replace = [&xml](const std::string& from, const std::string& to) {
        const std::size_t at = xml.find(from);
        if (at != std::string::npos) xml.replace(at, from.size(), to);
        return at != std::string::npos;
      };
      if (!replace("<IdentityCA>file:" + p.dir + "/ca.pem",
                   "<IdentityCA>file:" + ss + "/cert.pem") ||
          !replace("file:" + p.dir + "/monitor/cert.pem", "file:" + ss + "/cert.pem") ||
          !replace("file:" + p.dir + "/monitor/key.pem", "file:" + ss + "/key.pem")) {
        p.error = "unexpected layout of " + p.dir + "/monitor/cyclonedds-security.xml";
      }
      p.self_signed_fragment = ss + "/cyclonedds-security.xml";
      std::ofstream(p.self_signed_fragment) << xml;
    }
    return p;
  }();
  return pki;
}

// CYCLONEDDS_URI of `identity`: the transport profile, then its security fragment.
std::string UriOf(const TestDomain& domain, const std::string& fragment) {
  return domain.config.uri + ",file://" + fragment;
}
std::string Identity(const TestDomain& domain, const std::string& name) {
  return UriOf(domain, SuitePki().dir + "/" + name + "/cyclonedds-security.xml");
}
std::vector<std::string> EnvOf(const std::string& uri) {
  return {"CYCLONEDDS_URI=" + uri};
}

nlohmann::json RunProbe(const std::string& uri, const std::string& args, const std::string& log) {
  int rc = 0;
  const auto lines = RunAndCapture(
      "CYCLONEDDS_URI='" + uri + "' " + BinDir() + "/etde-security-probe " + args, log, &rc);
  if (rc != 0 || lines.empty()) return {{"error", "probe failed, see " + log}};
  return nlohmann::json::parse(lines.back());
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(line);
  return lines;
}

TEST(Security, SecuredRunGivesTheOfflineReportsAndNoPlaintextReport) {
  const Pki& pki = SuitePki();
  ASSERT_EQ(pki.error, "");
  TestDomain domain("Security.SecuredRunGivesTheOfflineReportsAndNoPlaintextReport");
  const std::string dir = TempDir("security_run");
  const OfflineReference ref = MakeOfflineReference(dir, kElbowApproach);
  ASSERT_EQ(ref.error, "");
  PacketCapture capture("", "lo");

  setenv("CYCLONEDDS_URI", Identity(domain, "surface").c_str(), 1);  // the test: a surface tool
  Observer observer(domain.domain);
  ProcessGroup procs;
  for (const std::string name : {"pose", "elbow", "tee"})
    procs.StartIn("", EnvOf(Identity(domain, name)), "etde-" + name, {}, dir + "/" + name + ".log");
  const pid_t monitor = procs.StartIn("", EnvOf(Identity(domain, "monitor")), "etde-monitor",
                                      {"--plain", "--reports", dir + "/monitor_reports.jsonl",
                                       "--until-frames", std::to_string(ref.reports.size())},
                                      dir + "/monitor.log");
  ASSERT_TRUE(observer.PumpUntil(
      [&] {
        return observer.LatestHealth("pose") && observer.LatestHealth("elbow") &&
               observer.LatestHealth("tee");
      },
      30.0))
      << "secured components did not come up; logs in " << dir;
  ASSERT_TRUE(observer.WaitForReportWriters(1, 10.0)) << "logs in " << dir;
  observer.Pump(3.0);  // authentication handshakes and matching between the components
  const pid_t camera =
      procs.StartIn("", EnvOf(Identity(domain, "camera")), "etde-camera",
                    {"--recording", ref.recording, "--wait-readers", "1"}, dir + "/camera.log");
  ASSERT_TRUE(observer.PumpUntil([&] { return observer.reports.size() >= ref.reports.size(); },
                                 30.0 + 0.1 * static_cast<double>(ref.reports.size())))
      << "got " << observer.reports.size() << " of " << ref.reports.size() << " reports; logs in "
      << dir;
  EXPECT_EQ(procs.Wait(camera, 10.0), 0);
  EXPECT_EQ(procs.Wait(monitor, 10.0), 0) << "the secured monitor did not get every report";
  capture.Stop();

  // etde-offline's "tracks" travel on etde/feature, not in the reports compared here.
  std::vector<nlohmann::json> expected;
  for (const std::string& line : ref.reports) {
    expected.push_back(nlohmann::json::parse(line));
    expected.back().erase("tracks");
  }
  for (std::size_t i = 0; i < ref.reports.size(); ++i) {
    const FrameReport& r = observer.reports[i].report;
    EXPECT_FALSE(r.degraded) << "frame " << r.frame_index;
    EXPECT_EQ(offline::CompareReportJson(expected[i],
                                         nlohmann::json::parse(offline::ReportToJsonLine(r)), 1e-6),
              "")
        << "frame " << i;
  }
  const std::vector<std::string> monitor_reports = ReadLines(dir + "/monitor_reports.jsonl");
  ASSERT_EQ(monitor_reports.size(), ref.reports.size());
  for (std::size_t i = 0; i < ref.reports.size(); ++i) {
    nlohmann::json m = nlohmann::json::parse(monitor_reports[i]);
    for (const char* k : {"degraded", "pose_held", "latency_ms", "received_ns"}) m.erase(k);
    EXPECT_EQ(offline::CompareReportJson(expected[i], m, 1e-6), "") << "monitor, frame " << i;
  }
  // The monitor's identity may not publish, not even its own health: it said so and went on.
  bool said = false;
  for (const std::string& line : ReadLines(dir + "/monitor.log"))
    said = said || line.find("not publishing its own health") != std::string::npos;
  EXPECT_TRUE(said) << "the monitor's health writer should be refused; see " << dir;

  if (!capture.error().empty()) {
    GTEST_SKIP() << "no packet capture (" << capture.error() << "): run as root to check the wire";
  }
  // Plaintext check. report_ns exists only in etde/report (when ETDE published the report):
  // encrypted, it must never appear. The frame stamps travel in plaintext on the on-board
  // topics (etde/frame, etde/work/*: open): the capture must see them, or it saw nothing.
  std::size_t report_ns_seen = 0, stamps_seen = 0;
  for (const auto& r : observer.reports) {
    const std::int64_t report_ns = r.report_ns;
    const std::int64_t stamp_ns = r.report.stamp_ns;
    report_ns_seen += capture.Contains(&report_ns, sizeof report_ns);
    stamps_seen += capture.Contains(&stamp_ns, sizeof stamp_ns);
  }
  std::printf(
      "captured %zu UDP datagrams (%zu bytes) on lo: %zu of %zu frame stamps, %zu of %zu "
      "report_ns in plaintext\n",
      capture.datagrams(), capture.bytes(), stamps_seen, observer.reports.size(), report_ns_seen,
      observer.reports.size());
  EXPECT_GE(stamps_seen * 10, observer.reports.size() * 9) << "the capture missed the frames";
  EXPECT_EQ(report_ns_seen, 0u) << "a report crossed in plaintext";
}

TEST(Security, ParticipantsWithoutAValidCertificateDiscoverAndReceiveNothing) {
  const Pki& pki = SuitePki();
  ASSERT_EQ(pki.error, "");
  TestDomain domain("Security.ParticipantsWithoutAValidCertificateDiscoverAndReceiveNothing");
  const std::string dir = TempDir("security_intruders");
  setenv("CYCLONEDDS_URI", Identity(domain, "surface").c_str(), 1);
  Observer observer(domain.domain);
  ProcessGroup procs;
  for (const std::string name : {"pose", "elbow", "tee"})
    procs.StartIn("", EnvOf(Identity(domain, name)), "etde-" + name, {}, dir + "/" + name + ".log");
  ASSERT_TRUE(observer.PumpUntil([&] { return observer.LatestHealth("pose") != nullptr; }, 30.0))
      << "logs in " << dir;
  procs.StartIn("", EnvOf(Identity(domain, "camera")), "etde-camera",
                {"--scenario", SourceDir() + "/config/scenarios/prototype.yaml", "--from", "4.0",
                 "--to", "6.0", "--loop", "--scenario-set", "camera.width=160", "--scenario-set",
                 "camera.height=120"},
                dir + "/camera.log");
  ASSERT_TRUE(observer.PumpUntil([&] { return observer.reports.size() >= 10; }, 30.0))
      << "the secured pipeline does not report; logs in " << dir;

  // Each probe listens for 5 s to reports, health and preview while the pipeline runs; all at
  // once, plus a valid surface identity as the control that there was something to receive.
  const std::string args = "--listen 5 --read etde/report etde/health etde/preview";
  struct Case {
    std::string name, uri;
    nlohmann::json result;
  };
  std::vector<Case> cases = {
      {"no security", domain.config.uri, {}},
      {"self-signed", UriOf(domain, pki.self_signed_fragment), {}},
      {"another CA", UriOf(domain, pki.other + "/monitor/cyclonedds-security.xml"), {}},
      {"valid surface identity (control)", Identity(domain, "surface"), {}},
  };
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    threads.emplace_back([&, i] {
      cases[i].result = RunProbe(cases[i].uri, args, dir + "/probe" + std::to_string(i) + ".log");
    });
  }
  for (auto& t : threads) t.join();
  observer.Pump(0.0);

  for (std::size_t i = 0; i < cases.size(); ++i) {
    const nlohmann::json& r = cases[i].result;
    std::printf("%-34s %s\n", cases[i].name.c_str(), r.dump().c_str());
    ASSERT_FALSE(r.contains("error")) << cases[i].name << ": " << r.dump();
    if (i + 1 == cases.size()) {
      EXPECT_GT(r["samples"].get<int>(), 0) << "the valid identity received nothing";
      EXPECT_FALSE(r["remote_publications"].empty());
      continue;
    }
    if (r["participant"] != "created") continue;  // refused locally: cannot even join
    EXPECT_EQ(r["samples"].get<int>(), 0) << cases[i].name << " received data";
    EXPECT_EQ(r["matched_writers"].get<int>(), 0) << cases[i].name << " matched a writer";
    EXPECT_TRUE(r["remote_publications"].empty()) << cases[i].name << " discovered endpoints";
    // Participant announcements (SPDP) are plaintext by the DDS Security specification, so
    // remote_participants may count them; every endpoint discovery (SEDP) and all data need an
    // authenticated, permitted participant.
  }
}

TEST(Security, MonitorIdentityCannotPublishWorkItemsOrReports) {
  const Pki& pki = SuitePki();
  ASSERT_EQ(pki.error, "");
  TestDomain domain("Security.MonitorIdentityCannotPublishWorkItemsOrReports");
  const std::string dir = TempDir("security_permissions");
  const std::string writes = "--listen 0 --try-write etde/work/elbow etde/work/tee etde/report";
  const nlohmann::json monitor =
      RunProbe(Identity(domain, "monitor"), writes + " --read etde/report etde/health etde/preview",
               dir + "/monitor.log");
  std::printf("monitor identity: %s\n", monitor.dump().c_str());
  ASSERT_EQ(monitor["participant"], "created") << monitor.dump();
  for (const std::string topic : {"etde/work/elbow", "etde/work/tee", "etde/report"}) {
    const std::string w = monitor["writers"][topic].get<std::string>();
    EXPECT_EQ(w.rfind("refused", 0), 0u) << "monitor could create a writer on " << topic;
    EXPECT_NE(w.find("Not Allowed By Security"), std::string::npos) << w;
  }
  for (const std::string topic : {"etde/report", "etde/health", "etde/preview"})
    EXPECT_EQ(monitor["readers"][topic], "created") << "monitor may read " << topic;

  // Control: the same writers are granted to ETDE's identity (the refusal is the permissions').
  const nlohmann::json pose = RunProbe(Identity(domain, "pose"), writes, dir + "/pose.log");
  std::printf("pose identity:    %s\n", pose.dump().c_str());
  for (const std::string topic : {"etde/work/elbow", "etde/work/tee", "etde/report"})
    EXPECT_EQ(pose["writers"][topic], "created") << "pose may write " << topic;
}

}  // namespace
}  // namespace etde::dds::test
