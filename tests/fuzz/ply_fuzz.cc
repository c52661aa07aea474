// PLY files (what ReadCloudFile takes for a file starting "ply": PCL's reader behind our checks).
#include "cloud_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3 || std::memcmp(data, "ply", 3) != 0) return 0;  // pcd_fuzz.cc covers the rest
  etde::fuzz::FuzzCloudFile("input.ply", etde::io::CloudFormat::kPly, data, size);
  return 0;
}
