// etde-sim: renders a scenario's run into a recording (docs/conventions.md) with ground truth
// beside it, or one frame into a preview PNG.
//   etde-sim SCENARIO OUT_DIR [--seed N] [--rate HZ] [--from M --to M] [--set k=v ...]
//            [--format pcd|pcd_ascii|pcd_compressed|ply] [--frame camera|optical]
//   etde-sim SCENARIO OUT.png --preview STATION [--seed N] [--set k=v ...]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "etde/io/cli.h"
#include "etde/io/config.h"
#include "etde/io/crash_safe_output.h"
#include "etde/io/errors.h"
#include "etde/io/recording.h"
#include "etde/sim/ground_truth_json.h"
#include "etde/sim/preview.h"
#include "etde/sim/scenario.h"
#include "etde/sim/simulator.h"

namespace {

namespace fs = std::filesystem;
using etde::io::ConfigError;

etde::io::CloudFormat ParseFormat(const std::string& name) {
  if (name == "pcd") return etde::io::CloudFormat::kPcdBinary;
  if (name == "pcd_compressed") return etde::io::CloudFormat::kPcdBinaryCompressed;
  return etde::io::ParseCloudFormat(name);  // pcd_binary, pcd_ascii, ply, ... or ConfigError
}

// A one-line progress bar on stderr, redrawn in place on a terminal, every 10 % otherwise.
class Progress {
 public:
  explicit Progress(std::uint64_t total) : total_(total), tty_(isatty(STDERR_FILENO) != 0) {}
  void Update(std::uint64_t done, double station) {
    const int percent = total_ == 0 ? 100 : static_cast<int>(100 * done / total_);
    if (!tty_ && percent / 10 == last_decile_ && done != total_) return;
    last_decile_ = percent / 10;
    constexpr int kWidth = 30;
    const int filled = percent * kWidth / 100;
    std::fprintf(stderr, "%s[%s%s] %3d%%  frame %llu/%llu  station %.2f m%s", tty_ ? "\r" : "",
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, '-').c_str(),
                 percent, static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_), station, tty_ ? "" : "\n");
    if (tty_ && done == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::uint64_t total_;
  bool tty_;
  int last_decile_ = -1;
};

int Run(const fs::path& scenario_file, const fs::path& out, const std::vector<std::string>& sets,
        std::uint64_t seed, std::optional<double> rate_opt, std::optional<double> from_opt,
        std::optional<double> to_opt, const std::string& format_name, const std::string& frame_name,
        std::optional<double> preview_station, const fs::path& config_file, bool quiet) {
  const etde::sim::Scenario scenario = etde::sim::LoadScenario(scenario_file, sets);
  etde::CameraParams camera = scenario.camera;
  if (!config_file.empty()) camera = etde::io::LoadParams(config_file).camera;
  const etde::sim::Simulator sim(scenario, camera, seed);

  etde::Frame frame;
  etde::sim::FrameTruth truth;
  if (preview_station) {
    const double station = *preview_station;
    if (station < 0.0 || station > sim.run_length_m()) {
      throw ConfigError("--preview: station " + std::to_string(station) +
                        " m is outside the run [0, " + std::to_string(sim.run_length_m()) + "] m");
    }
    sim.Render(station, 0, frame, truth);
    etde::sim::PreviewOptions options;
    options.caption = scenario.name + " at station " + std::to_string(station) + " m: range | " +
                      "intensity | top view";
    etde::sim::WritePreviewPng(frame, out, options);
    if (!quiet) {
      std::cerr << "etde-sim: wrote " << out.string() << " (" << options.caption << ")\n";
      std::cerr << etde::sim::GroundTruthJson(truth) << "\n";
    }
    return etde::io::kExitOk;
  }

  const double rate = rate_opt.value_or(camera.rate_hz);
  if (!(rate > 0.0 && rate <= 1000.0)) throw ConfigError("--rate: must be in (0, 1000] Hz");
  const double from = from_opt.value_or(0.0);
  const double to = to_opt.value_or(sim.run_length_m());
  if (from < 0.0 || to > sim.run_length_m() + 1e-9 || to < from) {
    throw ConfigError("--from/--to: need 0 <= from <= to <= " + std::to_string(sim.run_length_m()) +
                      " m (the run's length)");
  }
  const etde::io::CloudFormat format = ParseFormat(format_name);
  const etde::io::PointFrame point_frame = etde::io::ParsePointFrame(frame_name);
  const std::uint64_t count = sim.FrameCount(rate, from, to);

  etde::io::RecordingWriter writer(out, format, point_frame);
  std::ofstream truth_file(out / "ground_truth.jsonl");
  if (!truth_file)
    throw etde::io::IoError((out / "ground_truth.jsonl").string() + ": cannot write");
  {
    nlohmann::json info = {{"scenario", scenario.name},
                           {"scenario_file", fs::absolute(scenario_file).string()},
                           {"overrides", sets},
                           {"seed", seed},
                           {"rate_hz", rate},
                           {"from_m", from},
                           {"to_m", to},
                           {"frames", count},
                           {"speed_m_s", scenario.trajectory.speed_m_s},
                           {"run_length_m", sim.run_length_m()},
                           {"frame", frame_name}};
    etde::io::WriteCompleteOrAbsent(out / "simulation.json", info.dump(2) + "\n");
  }
  Progress progress(count);
  for (std::uint64_t k = 0; k < count; ++k) {
    const double station = sim.StationOfFrame(k, rate, from);
    sim.Render(station, k, frame, truth);
    writer.Write(frame);
    truth_file << etde::sim::GroundTruthJson(truth) << '\n';
    if (!quiet) progress.Update(k + 1, station);
  }
  truth_file.flush();
  if (!truth_file)
    throw etde::io::IoError((out / "ground_truth.jsonl").string() + ": write failed");
  // Last: frames.csv appears (the recording is complete) once every frame and the ground truth
  // are on disk.
  writer.Close();
  if (!quiet) {
    std::cerr << "etde-sim: wrote " << count << " frames to " << out.string() << "\n";
  }
  return etde::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Renders a simulated ToF pipeline run (config/scenarios/README.md) into a recording "
      "directory (frame files + frames.csv, docs/conventions.md) with ground_truth.jsonl and "
      "simulation.json beside it; or, with --preview, one frame into a PNG (range | intensity | "
      "top view). Deterministic for a given seed.",
      "etde-sim"};
  fs::path scenario_file;
  fs::path out;
  std::vector<std::string> sets;
  std::uint64_t seed = 1;
  std::optional<double> rate;
  std::optional<double> from;
  std::optional<double> to;
  std::optional<double> preview;
  std::string format = "pcd";
  std::string frame = "camera";
  fs::path config_file;
  bool quiet = false;
  app.add_option("SCENARIO", scenario_file, "scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("OUT", out, "output recording directory (or the PNG file with --preview)")
      ->required();
  app.add_option("--seed", seed, "noise seed (same seed, same frames)");
  app.add_option("--rate", rate, "frame rate in Hz (default: the camera's rate_hz)");
  app.add_option("--from", from, "first station, metres along the centreline (default 0)");
  app.add_option("--to", to, "last station, metres (default: the run's end)");
  app.add_option("--set", sets,
                 "override a scenario key, e.g. --set trajectory.roll_deg=90 "
                 "--set segments.1.direction_deg=-90 (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--format", format,
                 "frame file format: pcd (binary), pcd_ascii, pcd_compressed, ply");
  app.add_option("--frame", frame, "frame of the stored points and gravity: camera | optical");
  app.add_option("--preview", preview,
                 "render only the frame at this station (m) into the PNG file OUT");
  app.add_option("--config", config_file,
                 "take the camera block from this main config (config/etde.yaml) instead of "
                 "the scenario's")
      ->check(CLI::ExistingFile);
  app.add_flag("-q,--quiet", quiet, "no progress output");
  if (const auto code = etde::io::ParseCommandLine(app, argc, argv)) return *code;
  return etde::io::RunReportingErrors("etde-sim", [&] {
    try {
      return Run(scenario_file, out, sets, seed, rate, from, to, format, frame, preview,
                 config_file, quiet);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());  // inconsistent scenario/camera: the user's to fix
    }
  });
}
