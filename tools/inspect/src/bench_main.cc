// etde-inspect-bench: writes a synthetic recording (default 200 frames of 640x480, binary PCD)
// and times reading and summarising it, against the floor of reading the files' bytes.
//   etde-inspect-bench --dir /tmp/etde_bench_rec
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "etde/inspect/summary.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"
#include "etde/io/recording.h"

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Rays of a 69°x51° pinhole camera hitting a pipe wall 0.25 m off axis; 10 % of pixels invalid.
void FillFrame(etde::Frame& f, std::uint32_t width, std::uint32_t height, std::uint64_t k) {
  std::mt19937 rng(static_cast<std::uint32_t>(k));
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  f.width = width;
  f.height = height;
  f.points.resize(static_cast<std::size_t>(width) * height);
  const float fx = static_cast<float>(width) / 2 / std::tan(0.5f * 69.0f * 3.14159265f / 180);
  const float fy = static_cast<float>(height) / 2 / std::tan(0.5f * 51.0f * 3.14159265f / 180);
  for (std::uint32_t v = 0; v < height; ++v) {
    for (std::uint32_t u = 0; u < width; ++u) {
      etde::PointXYZI& p = f.points[static_cast<std::size_t>(v) * width + u];
      const float y = (static_cast<float>(u) - width / 2.0f) / fx;
      const float z = (static_cast<float>(v) - height / 2.0f) / fy;
      const float lateral = std::sqrt(y * y + z * z);
      if (unit(rng) < 0.1f || lateral < 0.03f) {
        const float nan = std::nanf("");
        p = {nan, nan, nan, 0.0f};
        continue;
      }
      const float x = 0.25f / lateral;  // depth where the ray meets the wall
      p = {x, y * x, z * x, 1000.0f * unit(rng)};
    }
  }
  f.meta.index = k;
  f.meta.odometer_m = 0.05 * static_cast<double>(k);
  f.meta.gravity = Eigen::Vector3d(0, 0, 1);
  f.meta.stamp_ns = static_cast<std::int64_t>(k) * 100'000'000;
  f.meta.has_stamp = true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Times etde-inspect's summary on a synthetic recording (writes it first).",
               "etde-inspect-bench"};
  std::filesystem::path dir = "/tmp/etde_inspect_bench";
  int frames = 200;
  std::uint32_t width = 640;
  std::uint32_t height = 480;
  std::string format = "pcd_binary";
  bool reuse = false;
  app.add_option("--dir", dir, "where to write the recording")->capture_default_str();
  app.add_option("--frames", frames, "frames")->capture_default_str()->check(CLI::Range(1, 100000));
  app.add_option("--width", width, "columns")->capture_default_str();
  app.add_option("--height", height, "rows")->capture_default_str();
  app.add_option("--format", format, "pcd_binary, pcd_ascii, pcd_binary_compressed or ply")
      ->capture_default_str();
  app.add_flag("--reuse", reuse, "time an existing recording in --dir instead of writing one");
  if (const auto exit_code = etde::io::ParseCommandLine(app, argc, argv)) return *exit_code;

  return etde::io::RunReportingErrors("etde-inspect-bench", [&] {
    if (!reuse) {
      const auto start = Clock::now();
      std::filesystem::remove_all(dir);
      etde::io::RecordingWriter writer(dir, etde::io::ParseCloudFormat(format));
      etde::Frame frame;
      for (int k = 0; k < frames; ++k) {
        FillFrame(frame, width, height, static_cast<std::uint64_t>(k));
        writer.Write(frame);
      }
      writer.Close();
      std::fprintf(stderr, "wrote %d frames of %ux%u to %s in %.2f s\n", frames, width, height,
                   dir.string().c_str(), Seconds(start));
    }
    etde::io::RecordingReader reader(dir);

    // Floor: the bytes of every file, read into one reused buffer.
    auto start = Clock::now();
    std::vector<char> bytes;
    std::size_t total_bytes = 0;
    for (std::size_t i = 0; i < reader.size(); ++i) {
      std::ifstream in(reader.file(i), std::ios::binary);
      bytes.resize(std::filesystem::file_size(reader.file(i)));
      in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      total_bytes += bytes.size();
    }
    const double raw_s = Seconds(start);

    start = Clock::now();
    etde::Frame frame;
    for (std::size_t i = 0; i < reader.size(); ++i) reader.Read(i, frame);
    const double read_s = Seconds(start);

    start = Clock::now();
    const etde::inspect::RecordingSummary summary = etde::inspect::SummarizeRecording(reader);
    const double summary_s = Seconds(start);

    std::printf("%zu frames %ux%u %s, %.1f MB\n", reader.size(), summary.width, summary.height,
                format.c_str(), static_cast<double>(total_bytes) / 1e6);
    std::printf("%-36s %10s %10s %8s\n", "stage", "total s", "ms/frame", "ratio");
    const auto row = [&](const char* name, double s) {
      std::printf("%-36s %10.3f %10.2f %8.2f\n", name, s,
                  1000.0 * s / static_cast<double>(reader.size()), s / raw_s);
    };
    row("read file bytes (baseline)", raw_s);
    row("RecordingReader::Read (PCL)", read_s);
    row("SummarizeRecording (read+summary)", summary_s);
    return etde::io::kExitOk;
  });
}
