// The property the cloud-file targets (pcd_fuzz.cc, ply_fuzz.cc) check: any bytes either make
// ReadCloudFile throw IoError, or give width × height points that survive a write and read
// back bit for bit (in the format under test and as PCD binary).
#pragma once

#include <cstring>
#include <string_view>

#include "etde/io/cloud_file.h"
#include "etde/io/errors.h"
#include "fuzz_support.h"

namespace etde::fuzz {

inline bool SamePoints(const Frame& a, const Frame& b) {
  return a.width == b.width && a.height == b.height && a.points.size() == b.points.size() &&
         (a.points.empty() ||
          std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(PointXYZI)) == 0);
}

inline void FuzzCloudFile(std::string_view name, io::CloudFormat round_trip,
                          const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = WriteScratch(name, data, size);
  Frame frame;
  try {
    io::ReadCloudFile(file, frame);
  } catch (const io::IoError&) {
    return;  // rejected with a message: the wanted outcome for garbage
  }
  ETDE_FUZZ_CHECK(frame.points.size() == static_cast<std::size_t>(frame.width) * frame.height);
  for (io::CloudFormat format : {round_trip, io::CloudFormat::kPcdBinary}) {
    const std::filesystem::path again =
        ScratchDir() / (std::string("again.") + std::string(io::CloudFileExtension(format)));
    io::WriteCloudFile(again, frame, format);
    Frame back;
    io::ReadCloudFile(again, back);
    ETDE_FUZZ_CHECK(SamePoints(frame, back));
  }
}

}  // namespace etde::fuzz
