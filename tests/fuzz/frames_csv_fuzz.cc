// frames.csv of a recording directory through RecordingReader (both point frames). The
// directory holds one valid cloud, frame_000000.pcd; any bytes either make the reader throw
// IoError or give rows whose gravity is a unit vector, whose odometer is finite and whose
// files lie inside the directory and read as clouds.
#include <cmath>

#include "etde/io/cloud_file.h"
#include "etde/io/errors.h"
#include "etde/io/recording.h"
#include "fuzz_support.h"

namespace {

const std::filesystem::path& RecordingDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = etde::fuzz::ScratchDir() / "recording";
    std::filesystem::create_directories(d);
    etde::Frame frame;
    frame.width = 2;
    frame.height = 1;
    frame.points = {{1.0f, 0.5f, -0.25f, 7.0f}, {2.0f, NAN, NAN, 0.0f}};
    etde::io::WriteCloudFile(d / "frame_000000.pcd", frame, etde::io::CloudFormat::kPcdBinary);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& dir = RecordingDir();
  {
    std::FILE* f = std::fopen((dir / "frames.csv").c_str(), "wb");
    ETDE_FUZZ_CHECK(f != nullptr);
    if (size > 0) ETDE_FUZZ_CHECK(std::fwrite(data, 1, size, f) == size);
    ETDE_FUZZ_CHECK(std::fclose(f) == 0);
  }
  for (etde::io::PointFrame point_frame :
       {etde::io::PointFrame::kCamera, etde::io::PointFrame::kOptical}) {
    try {
      etde::io::RecordingReader reader(dir, point_frame);
      etde::Frame frame;
      for (std::size_t i = 0; i < reader.size(); ++i) {
        const etde::FrameMeta& meta = reader.meta(i);
        ETDE_FUZZ_CHECK(std::isfinite(meta.odometer_m));
        ETDE_FUZZ_CHECK(std::abs(meta.gravity.norm() - 1.0) < 1e-9);
        const std::filesystem::path file = reader.file(i);
        ETDE_FUZZ_CHECK(file.parent_path() == dir);
        reader.Read(i, frame);
        ETDE_FUZZ_CHECK(frame.points.size() == 2);
      }
    } catch (const etde::io::IoError&) {
    }
  }
  return 0;
}
