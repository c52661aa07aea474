// Internal to etde_io: the point-cloud codecs behind ReadCloudFile / WriteCloudFile
// (cloud_file.h). PCD (pcd_codec.cc) needs no PCL, so recordings are read and written the
// same way on every architecture, the ARM targets included; PLY (ply_pcl.cc) goes through
// PCL and is built only where PCL is (x86; ETDE_IO_HAVE_PLY).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "etde/frame.h"
#include "etde/io/cloud_file.h"

namespace etde::io::detail {

// Throws IoError "<file>: <what>".
[[noreturn]] void FailFile(const std::filesystem::path& file, const std::string& what);
std::uintmax_t FileSizeOf(const std::filesystem::path& file);

// One field of a point record, as a PCD header (or PCL's PLY reader) declares it.
struct CloudField {
  std::string name;
  char type = 'F';           // 'F' float, 'I' signed, 'U' unsigned
  std::uint32_t size = 4;    // bytes of one element
  std::uint32_t count = 1;   // elements
  std::uint32_t offset = 0;  // byte offset in the point record
};

// Copies x y z intensity (each must be one float32; other fields are skipped) of `count`
// records of `point_step` bytes into out.points. Throws IoError naming the missing or
// mistyped field.
void CopyXyzi(const std::filesystem::path& file, const std::vector<CloudField>& fields,
              std::uint32_t point_step, const std::uint8_t* data, std::size_t count, Frame& out);
// Checks that x y z intensity are present as single float32 fields (CopyXyzi's check alone).
void CheckXyziFields(const std::filesystem::path& file, const std::vector<CloudField>& fields,
                     std::uint32_t point_step);

void ReadPcd(const std::filesystem::path& file, Frame& out);
void WritePcd(const std::filesystem::path& file, const Frame& frame, CloudFormat format);
void ReadPly(const std::filesystem::path& file, Frame& out);
void WritePly(const std::filesystem::path& file, const Frame& frame);

}  // namespace etde::io::detail
