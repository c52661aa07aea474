// PCD files (ascii, binary, binary_compressed: the header decides) through ReadCloudFile.
#include "cloud_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The PLY reader has its own target (ply_fuzz.cc).
  if (size >= 3 && std::memcmp(data, "ply", 3) == 0) return 0;
  etde::fuzz::FuzzCloudFile("input.pcd", etde::io::CloudFormat::kPcdBinaryCompressed, data, size);
  return 0;
}
