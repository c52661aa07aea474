// etde-inspect RECORDING: a summary of a recording directory (docs/conventions.md format).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "etde/inspect/summary.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"
#include "etde/io/recording.h"

namespace {

// "\r" updates on a terminal (at most 10 per second), a line per 10 % otherwise.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0) {}
  void operator()(std::size_t done, std::size_t total) {
    if (!enabled_ || total < 2) return;
    const auto now = std::chrono::steady_clock::now();
    if (tty_) {
      if (done != total && now - last_ < std::chrono::milliseconds(100)) return;
      last_ = now;
      std::fprintf(stderr, "\retde-inspect: frame %zu/%zu", done, total);
      if (done == total) std::fprintf(stderr, "\n");
    } else {
      const std::size_t tenth = done * 10 / total;
      if (tenth == last_tenth_) return;
      last_tenth_ = tenth;
      std::fprintf(stderr, "etde-inspect: frame %zu/%zu\n", done, total);
    }
  }

 private:
  bool enabled_;
  bool tty_;
  std::chrono::steady_clock::time_point last_{};
  std::size_t last_tenth_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Summarises a recording directory: frame count, resolution, valid-point ratio, range "
      "min/median/max (range = |p|; median = median of the frame medians), odometer span and "
      "monotonicity, gravity sanity (recorded length, mean direction, spread).",
      "etde-inspect"};
  std::string recording;
  std::string frame_name = "camera";
  bool json = false;
  bool quiet = false;
  app.add_option("RECORDING", recording, "recording directory (frame files + frames.csv)")
      ->required();
  app.add_option("--frame", frame_name,
                 "frame the recording's points and gravity are stored in: camera (X forward, "
                 "Y right, Z down) or optical (x right, y down, z forward)")
      ->check(CLI::IsMember({"camera", "optical"}))
      ->capture_default_str();
  app.add_flag("--json", json, "print one JSON object on stdout instead of text");
  app.add_flag("-q,--quiet", quiet, "no progress on stderr");
  if (const auto exit_code = etde::io::ParseCommandLine(app, argc, argv)) return *exit_code;

  return etde::io::RunReportingErrors("etde-inspect", [&] {
    etde::io::RecordingReader reader(recording, etde::io::ParsePointFrame(frame_name));
    Progress progress(!quiet);
    const etde::inspect::RecordingSummary summary = etde::inspect::SummarizeRecording(
        reader, [&](std::size_t done, std::size_t total) { progress(done, total); });
    if (json) {
      nlohmann::json j = etde::inspect::SummaryToJson(summary);
      j["recording"] = recording;
      j["frame"] = frame_name;
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "recording:     " << recording << " (" << frame_name << " frame)\n"
                << etde::inspect::SummaryToText(summary);
    }
    return etde::io::kExitOk;
  });
}
