// The pipeline across boards, in network namespaces (deploy/netns-lab, deploy/lab/hosts.yaml):
// pig-main runs the camera, ETDE (etde-pose) and the tether relay, pig-aux EDE and TDE, the
// surface station the monitor. Each test makes its own lab and domains and checks that it
// leaves no namespace, veth or process behind. Needs root (CI runs it as root).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "etde/dds/clock.h"
#include "etde/dds/qos.h"
#include "etde/offline/report_json.h"
#include "harness.h"
#include "lab.h"
#include "packet_capture.h"

namespace etde::dds::test {
namespace {

using nlohmann::json;

void Sleep(double s) {
  std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

// Waits until `pred()` holds, polling every 50 ms, for at most `timeout_s`.
template <typename Pred>
bool WaitFor(Pred pred, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    Sleep(0.05);
  }
  return true;
}

// The components of one lab run; every process is started through `procs`.
struct Boards {
  Lab& lab;
  ProcessGroup& procs;
  std::string dir;
  std::vector<std::string> extra;  // e.g. --set camera.rate_hz=30, given to every component
  std::vector<pid_t> pids;
  // DDS Security (deploy/security/make-pki.sh output), or empty: every process runs with the
  // identity named like it (etde-pose: pose), appended to its profile.
  std::string pki;

  std::string Fragment(const std::string& host, const std::string& exe) const {
    std::string f = pki.empty()
                        ? std::string()
                        : ",file://" + pki + "/" + exe.substr(5) + "/cyclonedds-security.xml";
    if (host == shm_host && (exe == "etde-camera" || exe == "etde-pose"))
      f += ",file://" + SourceDir() + "/deploy/cyclonedds-shm.xml";
    return f;
  }
  pid_t Start(const std::string& host, const std::string& network, const std::string& exe,
              std::vector<std::string> args, const std::string& log) {
    const int domain = network == "tether" ? lab.tether_domain : lab.onboard_domain;
    args.insert(args.begin(), {"--domain", std::to_string(domain)});
    args.insert(args.end(), extra.begin(), extra.end());
    const pid_t pid =
        procs.StartIn(lab.Ns(host), {lab.ProfileEnv(host, network) + Fragment(host, exe)}, exe,
                      args, dir + "/" + log);
    pids.push_back(pid);
    return pid;
  }
  std::vector<std::string> pose_args;  // e.g. --stage-log FILE
  // Shared memory (deploy/cyclonedds-shm.xml) for the camera and ETDE on this host, or none.
  std::string shm_host = {};

  void StartWorkers() {
    Start("pig-aux", "onboard", "etde-elbow", {}, "elbow.log");
    Start("pig-aux", "onboard", "etde-tee", {}, "tee.log");
    Start("pig-main", "onboard", "etde-pose", pose_args, "pose.log");
  }
  void StartTether() {
    Start("pig-main", "onboard", "etde-tether",
          {"--tether-config",
           "file://" + lab.Profile("pig-main", "tether") + Fragment("pig-main", "etde-tether"),
           "--tether-domain", std::to_string(lab.tether_domain)},
          "tether.log");
  }
  pid_t StartMonitor(const std::string& host, const std::string& network, const std::string& name) {
    return Start(
        host, network, "etde-monitor",
        {"--plain", "--reports", dir + "/" + name + "_reports.jsonl", "--events",
         dir + "/" + name + "_events.jsonl", "--preview", dir + "/" + name + "_preview.jsonl"},
        name + "_monitor.log");
  }
  // The boards and the surface station: EDE, TDE, ETDE, the tether relay and the surface's
  // monitor ("surface"), with `onboard_record` also a monitor in pig-main ("pigmain", the
  // on-board record). Waits up to `timeout_s` until the surface has seen every on-board
  // component's health (discovery crossed both links; the on-board record's too), then 1 s for
  // the report endpoints to match. Returns whether they all came up.
  bool StartAndWaitForSurface(double timeout_s, bool onboard_record = false);
};

// The components whose health the monitor `name` has seen (its events log).
std::set<std::string> HealthSeen(const std::string& dir, const std::string& name) {
  std::set<std::string> seen;
  for (const auto& line : ReadLines(dir + "/" + name + "_events.jsonl")) {
    const auto j = json::parse(line, nullptr, false);
    if (j.is_object() && j.value("event", "") == "health" && j.contains("component")) {
      seen.insert(j["component"].get<std::string>());
    }
  }
  return seen;
}

bool SawAll(const std::string& dir, const std::string& name,
            std::initializer_list<const char*> components) {
  const auto seen = HealthSeen(dir, name);
  for (const char* c : components) {
    if (!seen.count(c)) return false;
  }
  return true;
}

bool Boards::StartAndWaitForSurface(double timeout_s, bool onboard_record) {
  StartWorkers();
  StartTether();
  if (onboard_record) StartMonitor("pig-main", "onboard", "pigmain");
  StartMonitor("surface", "tether", "surface");
  const bool up = WaitFor(
      [&] {
        return SawAll(dir, "surface", {"pose", "elbow", "tee", "tether"}) &&
               (!onboard_record || SawAll(dir, "pigmain", {"pose", "elbow", "tee"}));
      },
      timeout_s);
  Sleep(1.0);  // let the relay's and the monitors' report endpoints match
  return up;
}

std::vector<json> Reports(const std::string& dir, const std::string& name) {
  std::vector<json> out;
  for (const auto& line : ReadLines(dir + "/" + name + "_reports.jsonl")) {
    out.push_back(json::parse(line));
  }
  return out;
}

// The surface monitor's reports are etde-offline's on the same frames (1e-6), none degraded.
void ExpectSurfaceReportsEqualOffline(const std::string& dir, const OfflineReference& ref) {
  const std::vector<json> got = Reports(dir, "surface");
  ASSERT_GE(got.size(), ref.reports.size());
  for (std::size_t i = 0; i < ref.reports.size(); ++i) {
    json r = got[i];
    EXPECT_FALSE(r["degraded"].get<bool>()) << "frame " << r["frame"];
    for (const char* k : {"degraded", "pose_held", "latency_ms", "received_ns"}) r.erase(k);
    json expected = json::parse(ref.reports[i]);
    expected.erase("tracks");  // etde-offline's tracks travel on etde/feature, not in reports
    EXPECT_EQ(offline::CompareReportJson(expected, r, 1e-6), "") << "frame " << i;
  }
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

// Replays the reference's recording from pig-main's camera until the surface monitor has every
// report, then waits for the camera to exit (0).
::testing::AssertionResult ReplayUntilSurfaceHasAll(Boards& boards, const OfflineReference& ref) {
  const std::string& dir = boards.dir;
  const pid_t camera =
      boards.Start("pig-main", "onboard", "etde-camera",
                   {"--recording", ref.recording, "--wait-readers", "1"}, "camera.log");
  if (!WaitFor(
          [&] { return ReadLines(dir + "/surface_reports.jsonl").size() >= ref.reports.size(); },
          30.0 + 0.1 * static_cast<double>(ref.reports.size()))) {
    return ::testing::AssertionFailure()
           << "the surface got " << ReadLines(dir + "/surface_reports.jsonl").size() << " of "
           << ref.reports.size() << " reports; logs in " << dir;
  }
  const int exit_code = boards.procs.Wait(camera, 10.0);
  if (exit_code != 0) return ::testing::AssertionFailure() << "etde-camera exited " << exit_code;
  return ::testing::AssertionSuccess();
}

constexpr std::uint64_t kFrameBytes160x120 = 160 * 120 * 16;  // PointXYZI, 16 B per point

TEST(Multihost, AcrossBoardsEqualsOffline) {
  const std::string dir = TempDir("multihost_across");
  const OfflineReference ref = MakeOfflineReference(dir, kElbowApproach);
  ASSERT_EQ(ref.error, "");
  ASSERT_GT(ref.reports.size(), 30u);
  std::vector<pid_t> pids;
  {
    Lab lab("mha", dir);
    ASSERT_EQ(lab.error(), "");
    ProcessGroup procs;
    Boards boards{lab, procs, dir, {}, {}, {}, {}};
    ASSERT_TRUE(boards.StartAndWaitForSurface(30.0))
        << "the surface monitor did not see every component; logs in " << dir;
    const LinkBytes onboard0 = lab.Bytes("pig-main", "onboard0");
    const LinkBytes tether0 = lab.Bytes("pig-main", "tether0");
    ASSERT_TRUE(ReplayUntilSurfaceHasAll(boards, ref));
    const LinkBytes onboard1 = lab.Bytes("pig-main", "onboard0");
    const LinkBytes tether1 = lab.Bytes("pig-main", "tether0");
    procs.StopAll();
    pids = boards.pids;
    EXPECT_EQ(lab.DownAndCheck(pids), "");

    ExpectSurfaceReportsEqualOffline(dir, ref);
    // The tracked features crossed the tether too (etde/feature, relayed): every track event
    // the surface logged equals that track in etde-offline's "tracks" of the same frame.
    std::map<std::uint64_t, json> offline_by_frame;
    for (const auto& line : ref.lines) {
      const json j = json::parse(line);
      offline_by_frame[j["frame"].get<std::uint64_t>()] = j;
    }
    int track_events = 0;
    for (const auto& line : ReadLines(dir + "/surface_events.jsonl")) {
      const json e = json::parse(line);
      if (e.value("event", "") != "track") continue;
      ++track_events;
      const auto f = offline_by_frame.find(e["frame"].get<std::uint64_t>());
      ASSERT_NE(f, offline_by_frame.end()) << e.dump();
      const json* same = nullptr;
      for (const auto& t : f->second["tracks"]) {
        if (t["id"] == e["track"]["id"]) same = &t;
      }
      ASSERT_NE(same, nullptr) << "no such track offline: " << e.dump();
      EXPECT_EQ(offline::CompareReportJson(*same, e["track"], 1e-6), "") << e.dump();
    }
    EXPECT_GT(track_events, 0) << "no track reached the surface";
    // Bytes: the work items went pig-main -> pig-aux; the frames stayed on pig-main; the
    // tether carried reports, health and the <= 1 Hz preview only, less than one frame in the
    // whole run.
    const std::uint64_t frames = ref.reports.size();
    const std::uint64_t onboard_tx = onboard1.tx - onboard0.tx;
    const std::uint64_t tether_bytes = (tether1.tx - tether0.tx) + (tether1.rx - tether0.rx);
    // The previews' payload (PreviewCloud: 68 B + 16 B per point), as the monitor received them.
    std::uint64_t preview_bytes = 0;
    for (const auto& line : ReadLines(dir + "/surface_preview.jsonl"))
      preview_bytes += 68 + 16 * json::parse(line)["points"].size();
    std::printf(
        "frames %llu (%llu B each): on-board pig-main->pig-aux %llu B (%.0f B/frame), "
        "tether both ways %llu B (%.0f B/frame), of which preview payload %llu B\n",
        static_cast<unsigned long long>(frames),
        static_cast<unsigned long long>(kFrameBytes160x120),
        static_cast<unsigned long long>(onboard_tx),
        static_cast<double>(onboard_tx) / static_cast<double>(frames),
        static_cast<unsigned long long>(tether_bytes),
        static_cast<double>(tether_bytes) / static_cast<double>(frames),
        static_cast<unsigned long long>(preview_bytes));
    EXPECT_GT(onboard_tx, frames * 2 * 1000) << "work items (two per frame) did not cross";
    EXPECT_LT(onboard_tx, frames * kFrameBytes160x120 / 2) << "frames crossed the on-board link";
    EXPECT_LT(tether_bytes, kFrameBytes160x120) << "something frame-sized crossed the tether";
    EXPECT_LT(tether_bytes - std::min(tether_bytes, preview_bytes), onboard_tx / 4)
        << "reports and health took more than a quarter of the work items' bytes";
  }
}

// Reports (a monitor's --reports lines) received in [from_ns, to_ns).
std::vector<json> Between(const std::vector<json>& reports, std::int64_t from_ns,
                          std::int64_t to_ns) {
  std::vector<json> out;
  for (const auto& r : reports) {
    const std::int64_t t = r["received_ns"].get<std::int64_t>();
    if (t >= from_ns && t < to_ns) out.push_back(r);
  }
  return out;
}

std::size_t CountComplete(const std::vector<json>& reports) {
  std::size_t n = 0;
  for (const auto& r : reports) n += !r["degraded"].get<bool>();
  return n;
}

std::vector<std::string> LiveCamera(const std::string& rate_hz) {
  return {"--scenario",
          SourceDir() + "/config/scenarios/prototype.yaml",
          "--from",
          "4.0",
          "--to",
          "6.0",
          "--loop",
          "--rate",
          rate_hz,
          "--scenario-set",
          "camera.width=160",
          "--scenario-set",
          "camera.height=120"};
}

// Shared memory on the camera's board and the network to the others (issue 14): the camera and
// ETDE in pig-main with deploy/cyclonedds-shm.xml and a RouDi, EDE/TDE in pig-aux and the monitor
// on the surface over the network; the surface's reports are etde-offline's. Network namespaces
// share /tmp and /dev/shm, so one RouDi serves the namespace (iceoryx 2.0's is one per machine;
// this executable's tests are RUN_SERIAL, so no other test's RouDi runs meanwhile).
TEST(Multihost, SharedMemoryOnTheCameraBoardEqualsOffline) {
  const std::string dir = TempDir("multihost_shm");
  const OfflineReference ref = MakeOfflineReference(dir, kElbowApproach);
  ASSERT_EQ(ref.error, "");
  ASSERT_GT(ref.reports.size(), 30u);
  std::vector<pid_t> pids;
  {
    Roudi roudi(SourceDir() + "/deploy/roudi.toml", dir + "/roudi.log");
    ASSERT_TRUE(roudi.up()) << "RouDi did not come up; see " << dir << "/roudi.log";
    Lab lab("mhs", dir);
    ASSERT_EQ(lab.error(), "");
    ProcessGroup procs;
    Boards boards{lab, procs, dir, {}, {}, {}, {}};
    boards.shm_host = "pig-main";
    ASSERT_TRUE(boards.StartAndWaitForSurface(30.0))
        << "the surface monitor did not see every component; logs in " << dir;
    ASSERT_TRUE(ReplayUntilSurfaceHasAll(boards, ref));
    procs.StopAll();
    pids = boards.pids;
    EXPECT_EQ(lab.DownAndCheck(pids), "");
  }
  ExpectSurfaceReportsEqualOffline(dir, ref);
  // The frames went into loaned chunks (etde-camera says which path it took), and neither the
  // camera nor ETDE fell back to the network.
  const auto logged = [&](const std::string& log, const std::string& text) {
    for (const std::string& line : ReadLines(dir + "/" + log))
      if (line.find(text) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(logged("camera.log", "loaned etde/frame/shm samples")) << "logs in " << dir;
  EXPECT_FALSE(logged("camera.log", "shared memory off")) << "logs in " << dir;
  EXPECT_FALSE(logged("pose.log", "shared memory off")) << "logs in " << dir;
}

TEST(Multihost, OnboardLinkLostDegradesThenRecovers) {
  constexpr double kPeriod = 0.1;  // config/etde.yaml camera.rate_hz = 10
  const std::string dir = TempDir("multihost_onboard_cut");
  std::vector<pid_t> pids;
  Lab lab("mhc", dir);
  ASSERT_EQ(lab.error(), "");
  ProcessGroup procs;
  Boards boards{lab, procs, dir, {}, {}, {}, {}};
  boards.StartWorkers();
  boards.StartMonitor("pig-main", "onboard", "pigmain");
  ASSERT_TRUE(WaitFor(
      [&] {
        return SawAll(dir, "pigmain", {"pose", "elbow", "tee"});
      },
      30.0))
      << "logs in " << dir;
  Sleep(1.0);
  boards.Start("pig-main", "onboard", "etde-camera", LiveCamera("10"), "camera.log");
  ASSERT_TRUE(WaitFor([&] { return CountComplete(Reports(dir, "pigmain")) >= 10; }, 30.0))
      << "no complete reports; logs in " << dir;

  // A cut shorter than the participant lease (2 s): the boards stay discovered, so complete
  // reports are back as soon as the link is; a cut longer than it: they are rediscovered.
  struct Cut {
    double seconds;
    std::int64_t t_cut = 0, t_restore = 0;
  };
  std::vector<Cut> cuts = {{1.5}, {4.0}};
  for (Cut& c : cuts) {
    c.t_cut = RealtimeNs();
    ASSERT_TRUE(lab.SetLink("onboard0", false));
    Sleep(c.seconds);
    c.t_restore = RealtimeNs();
    ASSERT_TRUE(lab.SetLink("onboard0", true));
    ASSERT_TRUE(WaitFor(
        [&] {
          return CountComplete(Between(Reports(dir, "pigmain"), c.t_restore, INT64_MAX)) >= 5;
        },
        10.0))
        << "reports never complete again after a " << c.seconds << " s cut; logs in " << dir;
  }
  procs.StopAll();
  EXPECT_EQ(lab.DownAndCheck(boards.pids), "");

  const std::vector<json> reports = Reports(dir, "pigmain");
  const double deadline_s = DeadlineSeconds(Topic::kElbowEstimate, kPeriod);
  for (const Cut& c : cuts) {
    const auto after_cut = Between(reports, c.t_cut, c.t_restore);
    std::int64_t t_degraded = 0;
    for (const auto& r : after_cut) {
      if (r["degraded"].get<bool>()) {
        t_degraded = r["received_ns"].get<std::int64_t>();
        break;
      }
    }
    ASSERT_NE(t_degraded, 0) << "no degraded report during the " << c.seconds << " s cut";
    const double to_degraded = static_cast<double>(t_degraded - c.t_cut) * 1e-9;
    EXPECT_LE(to_degraded, deadline_s) << "degraded " << to_degraded << " s after the cut";
    // Every report once the results in flight are accounted for is degraded.
    const auto during =
        Between(reports, c.t_cut + static_cast<std::int64_t>(deadline_s * 1e9), c.t_restore);
    EXPECT_GE(during.size(), static_cast<std::size_t>(c.seconds / kPeriod / 2))
        << "ETDE stopped publishing while the on-board link was down";
    EXPECT_EQ(CountComplete(during), 0u);
    std::int64_t t_complete = 0;
    for (const auto& r : Between(reports, c.t_restore, INT64_MAX)) {
      if (!r["degraded"].get<bool>()) {
        t_complete = r["received_ns"].get<std::int64_t>();
        break;
      }
    }
    ASSERT_NE(t_complete, 0);
    const double to_complete = static_cast<double>(t_complete - c.t_restore) * 1e-9;
    std::printf(
        "on-board cut %.1f s: degraded %.0f ms after the cut (deadline %.0f ms), "
        "complete %.0f ms after the restore\n",
        c.seconds, to_degraded * 1e3, deadline_s * 1e3, to_complete * 1e3);
    // Within the lease the boards never forgot each other: complete within 1 s. After a longer
    // cut they rediscover each other at the next SPDP (0.8 x the 2 s lease) plus a frame.
    EXPECT_LE(to_complete, c.seconds < 2.0 ? 1.0 : 1.6 + 1.0);
  }
}

std::vector<double> Latencies(const std::vector<json>& reports) {
  std::vector<double> v;
  for (const auto& r : reports) v.push_back(r["latency_ms"].get<double>());
  return v;
}

double P99Latency(const std::vector<json>& reports) {
  return Percentile(Latencies(reports), 0.99);
}

// The chance that machine noise alone gives p99(a) >= ratio x p99(b): how often a random split
// of the same latencies into groups of a's and b's sizes does (a permutation test, fixed seed).
// Noise that hits both kinds of window alike cannot tell them apart; an effect of the tether
// on its windows can.
double PermutationP(const std::vector<double>& a, const std::vector<double>& b, double ratio) {
  std::vector<double> all(a);
  all.insert(all.end(), b.begin(), b.end());
  std::mt19937 rng(20261225);
  constexpr int kShuffles = 2000;
  int hits = 0;
  const auto split = static_cast<std::ptrdiff_t>(a.size());
  for (int i = 0; i < kShuffles; ++i) {
    std::shuffle(all.begin(), all.end(), rng);
    const std::vector<double> x(all.begin(), all.begin() + split),
        y(all.begin() + split, all.end());
    hits += Percentile(x, 0.99) >= ratio * Percentile(y, 0.99);
  }
  return (hits + 1.0) / (kShuffles + 1.0);
}

// Where one on-board report's camera->report time went: etde-pose --stage-log (camera publish,
// frame taken, work items sent, EDE/TDE results taken, report published) joined with the
// pig-main monitor's receipt, in ms per stage; and the lab command nearest to the frame.
struct Stages {
  double hop = NAN, pose = NAN, results = NAN, assemble = NAN, to_monitor = NAN;
};

Stages BreakDown(const json& report, const json& stage) {
  Stages s;
  const auto ms = [](std::int64_t a, std::int64_t b) { return static_cast<double>(b - a) * 1e-6; };
  const auto at = [&](const char* key) { return stage[key].get<std::int64_t>(); };
  const std::int64_t publish = at("publish_ns"), taken = at("taken_ns"), work = at("work_ns"),
                     report_ns = at("report_ns");
  const std::int64_t results = std::max(at("elbow_ns"), at("tee_ns"));
  s.hop = ms(publish, taken);
  s.pose = ms(taken, work);
  if (at("elbow_ns") != 0 && at("tee_ns") != 0) {  // else a result missing: degraded
    s.results = ms(work, results);
    s.assemble = ms(results, report_ns);
  }
  s.to_monitor = ms(report_ns, report["received_ns"].get<std::int64_t>());
  return s;
}

// ms from the nearest lab command's [start, end] to [from_ns, to_ns] (0: they overlap).
double NearestAction(const std::vector<Lab::Action>& actions, std::int64_t from_ns,
                     std::int64_t to_ns, std::string* what) {
  double best = INFINITY;
  for (const Lab::Action& a : actions) {
    const std::int64_t gap = a.end_ns < from_ns   ? from_ns - a.end_ns
                             : a.start_ns > to_ns ? a.start_ns - to_ns
                                                  : 0;
    const double gap_ms = static_cast<double>(gap) * 1e-6;
    if (gap_ms < best) {
      best = gap_ms;
      *what = a.what;
    }
  }
  return best;
}

// The tether capped at 2 Mbit/s and dropping 5 %, then cut for 5 s: the on-board loop does not
// notice. Clean and impaired windows of equal length alternate in ABBA order (the cut paired
// with a clean window as long), so the machine's load and the lab's own commands hit both alike;
// the camera->report p99 of each side is over the same time and about as many reports.
TEST(Multihost, TetherCannotStallThePig) {
  const std::string dir = TempDir("multihost_tether");
  Lab lab("mhb", dir);
  ASSERT_EQ(lab.error(), "");
  ProcessGroup procs;
  // 10 Hz (config/etde.yaml): EDE and TDE have 100 ms per item, so a degraded report would be
  // the tether's doing, not the shared machine's load (the bench measures 30 Hz).
  Boards boards{lab, procs, dir, {}, {}, {}, {"--stage-log", dir + "/pose_stages.jsonl"}};
  ASSERT_TRUE(boards.StartAndWaitForSurface(30.0, /*onboard_record=*/true)) << "logs in " << dir;
  boards.Start("pig-main", "onboard", "etde-camera", LiveCamera("10"), "camera.log");
  ASSERT_TRUE(WaitFor([&] { return CountComplete(Reports(dir, "pigmain")) >= 20; }, 30.0))
      << "no complete reports; logs in " << dir;
  Sleep(1.0);  // past the start-up

  struct Window {
    bool impaired;
    std::int64_t from = 0, to = 0;
    LinkBytes tether0_from{}, tether0_to{};
    bool cut = false;
  };
  std::vector<Window> windows;
  const auto impair = [&](bool on) {
    return on ? lab.Command("tether cap 2000") && lab.Command("tether loss 5")
              : lab.Command("tether clear");
  };
  constexpr int kPairs = 12;
  constexpr double kWindowS = 3.0;
  for (int i = 0; i < 2 * kPairs; ++i) {
    // ABBA: clean, impaired, impaired, clean, clean, ...
    Window w{((i + 1) / 2) % 2 == 1};
    ASSERT_TRUE(impair(w.impaired));
    w.tether0_from = lab.Bytes("pig-main", "tether0");
    w.from = RealtimeNs();
    Sleep(kWindowS);
    w.to = RealtimeNs();
    w.tether0_to = lab.Bytes("pig-main", "tether0");
    windows.push_back(w);
  }
  // Capped and lossy, then cut for 5 s, restored, and 2 s for the surface to get reports again
  // (all of it impaired); then a clean window as long.
  constexpr double kCutS = 5.0, kBackS = 2.0;
  ASSERT_TRUE(impair(true));
  Window cut{true};
  cut.cut = true;
  cut.from = RealtimeNs();
  ASSERT_TRUE(lab.SetLink("tether0", false));
  Sleep(kCutS);
  const std::int64_t t_restore = RealtimeNs();
  ASSERT_TRUE(lab.SetLink("tether0", true));
  WaitFor([&] { return !Between(Reports(dir, "surface"), t_restore, INT64_MAX).empty(); }, kBackS);
  Sleep(std::max(0.0, kBackS - static_cast<double>(RealtimeNs() - t_restore) * 1e-9));
  cut.to = RealtimeNs();
  ASSERT_TRUE(impair(false));
  Window last{false};
  last.from = RealtimeNs();
  Sleep(static_cast<double>(cut.to - cut.from) * 1e-9);
  last.to = RealtimeNs();
  windows.push_back(cut);
  windows.push_back(last);
  // Whether the surface got reports after the cut, given a while longer than 2 s if need be.
  const bool surface_back =
      WaitFor([&] { return !Between(Reports(dir, "surface"), t_restore, INT64_MAX).empty(); }, 8.0);
  procs.StopAll();
  EXPECT_EQ(lab.DownAndCheck(boards.pids), "");

  const std::vector<json> onboard = Reports(dir, "pigmain");
  std::map<std::uint64_t, json> stages;  // etde-pose --stage-log, by frame
  for (const auto& line : ReadLines(dir + "/pose_stages.jsonl")) {
    const json j = json::parse(line);
    stages[j["frame"].get<std::uint64_t>()] = j;
  }
  // A report the camera made degraded: its next frame was published less than half a period
  // later (the camera stalled, then caught up), so by Fig. 14 EDE/TDE had no time for it --
  // whatever the tether did. Counted apart.
  const auto camera_burst = [&](std::uint64_t frame) {
    const auto a = stages.find(frame), b = stages.find(frame + 1);
    return a != stages.end() && b != stages.end() &&
           b->second["publish_ns"].get<std::int64_t>() -
                   a->second["publish_ns"].get<std::int64_t>() <
               50000000;
  };
  std::vector<json> clean, impaired;
  std::size_t degraded = 0, degraded_clean = 0, degraded_by_camera = 0;
  for (const Window& w : windows) {
    for (const auto& r : Between(onboard, w.from, w.to)) {
      (w.impaired ? impaired : clean).push_back(r);
      if (!r["degraded"].get<bool>()) continue;
      if (camera_burst(r["frame"].get<std::uint64_t>())) {
        ++degraded_by_camera;
        continue;
      }
      ++degraded;
      degraded_clean += !w.impaired;
    }
  }
  const double p99_clean = P99Latency(clean), p99_impaired = P99Latency(impaired);
  std::printf(
      "on-board reports: clean %zu (p99 %.2f ms), tether impaired or cut %zu (p99 %.2f "
      "ms), ratio %.2f, degraded %zu (%zu of them in clean windows; %zu more the camera's: its "
      "next frame < 50 ms later)\n",
      clean.size(), p99_clean, impaired.size(), p99_impaired, p99_impaired / p99_clean, degraded,
      degraded_clean, degraded_by_camera);
  for (const Window& w : windows) {
    if (w.tether0_to.tx == 0) continue;
    std::printf("  window %s: tether pig-main->surface %.0f B/s, surface<-pig-main reports %zu\n",
                w.impaired ? "impaired" : "clean   ",
                static_cast<double>(w.tether0_to.tx - w.tether0_from.tx) / kWindowS,
                Between(Reports(dir, "surface"), w.from, w.to).size());
  }
  // The tail, stage by stage, and how near each slow report was to one of the lab's commands
  // (nft rules, ip link, the byte counters), against how near every report was.
  const double tail_ms = std::min(p99_clean, p99_impaired);
  std::size_t near_all = 0, all = 0, near_tail = 0, tail = 0, tail_impaired = 0;
  std::map<std::string, int> tail_by_stage;  // the stage that took longest
  std::printf(
      "  slowest on-board reports (>= %.2f ms): window, latency = frame hop + ETDE + EDE/TDE + "
      "fuse + report hop (ms), nearest lab command\n",
      tail_ms);
  for (const Window& w : windows) {
    for (const auto& r : Between(onboard, w.from, w.to)) {
      const auto st = stages.find(r["frame"].get<std::uint64_t>());
      if (st == stages.end()) continue;
      std::string what;
      const double near = NearestAction(lab.actions(), st->second["publish_ns"].get<std::int64_t>(),
                                        r["received_ns"].get<std::int64_t>(), &what);
      ++all;
      near_all += near < 100.0;
      const double latency = r["latency_ms"].get<double>();
      if (latency < tail_ms) continue;
      ++tail;
      near_tail += near < 100.0;
      const Stages s = BreakDown(r, st->second);
      tail_impaired += w.impaired;
      const std::pair<double, const char*> longest =
          std::max<std::pair<double, const char*>>({{s.hop, "frame hop"},
                                                    {s.pose, "ETDE"},
                                                    {s.results, "EDE/TDE"},
                                                    {s.assemble, "fuse"},
                                                    {s.to_monitor, "report hop"}});
      ++tail_by_stage[std::isnan(s.results) ? "EDE/TDE result missing" : longest.second];
      std::printf("    %s frame %llu: %.2f = %.2f + %.2f + %.2f + %.2f + %.2f; %.0f ms from '%s'\n",
                  w.cut        ? "cut     "
                  : w.impaired ? "impaired"
                               : "clean   ",
                  static_cast<unsigned long long>(r["frame"].get<std::uint64_t>()), latency, s.hop,
                  s.pose, s.results, s.assemble, s.to_monitor, near, what.c_str());
    }
  }
  std::printf(
      "  within 100 ms of a lab command: %zu of %zu slowest reports, %zu of %zu reports in all\n",
      near_tail, tail, near_all, all);
  std::printf("  slowest reports: %zu in clean windows, %zu impaired or cut; longest stage:",
              tail - tail_impaired, tail_impaired);
  for (const auto& [stage, n] : tail_by_stage) std::printf(" %s %d", stage.c_str(), n);
  std::printf("\n");
  EXPECT_EQ(degraded, 0u);
  EXPECT_GT(clean.size(), 350u);
  EXPECT_GT(impaired.size(), 350u);
  // The 1.5x bound on the p99s. At ~430 reports per side a p99 is the 5th-slowest report, and on
  // a shared machine a few reports of 10-90 ms (frame hop and EDE/TDE waiting for a CPU) fall in
  // either kind of window alike (docs/results.md, "The tether test's p99"); so by default a
  // ratio above 1.5 fails only when the permutation test says the windows' kind explains it
  // (p < 0.05). ETDE_MULTIHOST_TIMING=1 asserts the bound alone.
  const double ratio = p99_impaired / p99_clean;
  const double p = PermutationP(Latencies(impaired), Latencies(clean), ratio);
  std::printf("  p99 ratio %.2f; chance of a ratio this high from noise alone %.3f\n", ratio, p);
  RecordProperty("p99_ratio_impaired_over_clean", std::to_string(ratio));
  RecordProperty("p99_ratio_noise_p", std::to_string(p));
  const char* timing = std::getenv("ETDE_MULTIHOST_TIMING");
  if (timing != nullptr && std::string(timing) == "1") {
    EXPECT_LE(p99_impaired, 1.5 * p99_clean);
  } else {
    EXPECT_TRUE(ratio <= 1.5 || p >= 0.05)
        << "impaired p99 " << p99_impaired << " ms > 1.5 x clean " << p99_clean
        << " ms, and noise alone explains a ratio this high with p = " << p << " only";
  }
  // The surface got reports through the impaired tether, and again soon after the cut.
  std::size_t surface_impaired = 0;
  for (const Window& w : windows) {
    if (w.impaired && !w.cut) {
      surface_impaired += Between(Reports(dir, "surface"), w.from, w.to).size();
    }
  }
  EXPECT_GT(surface_impaired, 200u) << "the capped, lossy tether carried (almost) no reports";
  ASSERT_TRUE(surface_back) << "the surface never got reports after the tether came back";
  const auto back = Between(Reports(dir, "surface"), t_restore, INT64_MAX);
  const double back_s =
      static_cast<double>(back.front()["received_ns"].get<std::int64_t>() - t_restore) * 1e-9;
  std::printf("surface: first report %.0f ms after the tether came back\n", back_s * 1e3);
  EXPECT_LE(back_s, 2.0);

  // No silent gap: every report the on-board record has, between the surface's first and last
  // report, reached the surface or is named in a "missed_reports" event of the surface's log.
  const std::vector<json> surface = Reports(dir, "surface");
  ASSERT_FALSE(surface.empty());
  const std::uint64_t first_frame = surface.front()["frame"].get<std::uint64_t>();
  const std::uint64_t last_frame = surface.back()["frame"].get<std::uint64_t>();
  std::set<std::uint64_t> accounted;
  for (const auto& r : surface) accounted.insert(r["frame"].get<std::uint64_t>());
  std::uint64_t missed = 0;
  for (const auto& line : ReadLines(dir + "/surface_events.jsonl")) {
    const json e = json::parse(line);
    if (e.value("event", "") != "missed_reports") continue;
    missed += e["count"].get<std::uint64_t>();
    for (auto f = e["first_frame"].get<std::uint64_t>(); f <= e["last_frame"].get<std::uint64_t>();
         ++f) {
      accounted.insert(f);
    }
  }
  std::size_t silent = 0, onboard_in_range = 0;
  for (const auto& r : onboard) {
    const std::uint64_t f = r["frame"].get<std::uint64_t>();
    if (f < first_frame || f > last_frame) continue;
    ++onboard_in_range;
    silent += accounted.count(f) == 0;
  }
  std::printf("surface: %zu reports, %llu missed and named in its events log, %zu silent\n",
              surface.size(), static_cast<unsigned long long>(missed), silent);
  EXPECT_GT(onboard_in_range, 500u);
  EXPECT_EQ(silent, 0u) << "reports lost on the tether without a missed_reports event";
}

// 4 (Security, issue 10): the split pipeline with every process under its own DDS Security
// identity (deploy/security/make-pki.sh: tether topics encrypted, on-board open) gives the same
// reports at the surface, and the tether carries no plaintext report or preview: no frame's
// capture stamp (a field of both) in the bytes captured on the surface's tether0, while the
// same stamps are all in the on-board link's plaintext work items (the capture's control).
TEST(Multihost, SecuredAcrossBoardsNoPlaintextOnTheTether) {
  const std::string dir = TempDir("multihost_secured");
  const OfflineReference ref = MakeOfflineReference(dir, kElbowApproach);
  ASSERT_EQ(ref.error, "");
  const std::string pki = dir + "/pki";
  ASSERT_EQ(std::system((SourceDir() + "/deploy/security/make-pki.sh " + pki + " >" + dir +
                         "/make-pki.log 2>&1")
                            .c_str()),
            0)
      << "see " << dir << "/make-pki.log";
  std::vector<std::int64_t> stamps;  // the recording's capture stamps (frames.csv, last column)
  for (const auto& line : ReadLines(ref.recording + "/frames.csv")) {
    const std::string last = line.substr(line.rfind(',') + 1);
    if (!last.empty() && std::isdigit(static_cast<unsigned char>(last[0])))
      stamps.push_back(std::stoll(last));
  }
  ASSERT_EQ(stamps.size(), ref.reports.size());
  std::vector<pid_t> pids;
  {
    Lab lab("mhs", dir);
    ASSERT_EQ(lab.error(), "");
    ProcessGroup procs;
    Boards boards{lab, procs, dir, {}, {}, pki, {}};
    PacketCapture tether(lab.Ns("surface"), "tether0");
    PacketCapture onboard(lab.Ns("pig-aux"), "onboard0");
    ASSERT_EQ(tether.error(), "");
    ASSERT_EQ(onboard.error(), "");
    ASSERT_TRUE(boards.StartAndWaitForSurface(40.0))
        << "the secured surface monitor did not see every component; logs in " << dir;
    Sleep(2.0);  // authentication handshakes, then the report endpoints match
    ASSERT_TRUE(ReplayUntilSurfaceHasAll(boards, ref));
    Sleep(1.5);  // at least one preview sample after the last report
    tether.Stop();
    onboard.Stop();
    procs.StopAll();
    pids = boards.pids;
    EXPECT_EQ(lab.DownAndCheck(pids), "");

    ExpectSurfaceReportsEqualOffline(dir, ref);
    std::size_t on_tether = 0, on_board = 0;
    for (const std::int64_t s : stamps) {
      on_tether += tether.Contains(&s, sizeof s);
      on_board += onboard.Contains(&s, sizeof s);
    }
    std::printf(
        "captured tether %zu datagrams (%zu B), on-board %zu (%zu B): frame stamps in "
        "plaintext on the tether %zu of %zu, on board %zu of %zu\n",
        tether.datagrams(), tether.bytes(), onboard.datagrams(), onboard.bytes(), on_tether,
        stamps.size(), on_board, stamps.size());
    EXPECT_GT(tether.bytes(), 10000u) << "nothing crossed the tether";
    EXPECT_GE(on_board * 10, stamps.size() * 9) << "the on-board capture missed the work items";
    EXPECT_EQ(on_tether, 0u) << "a report or preview crossed the tether in plaintext";
  }
}

}  // namespace
}  // namespace etde::dds::test
