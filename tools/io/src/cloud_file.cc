// Format names and the file checks every codec shares; PCD in pcd_codec.cc (no PCL), PLY in
// ply_pcl.cc (PCL, where it is built: ETDE_IO_HAVE_PLY).
#include "etde/io/cloud_file.h"

#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include "cloud_codec.h"
#include "etde/io/errors.h"

namespace etde::io {

namespace detail {

namespace fs = std::filesystem;

void FailFile(const fs::path& file, const std::string& what) {
  throw IoError(file.string() + ": " + what);
}

std::uintmax_t FileSizeOf(const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) FailFile(file, "cannot read the file size: " + ec.message());
  return size;
}

namespace {

constexpr const char* kFieldNames[4] = {"x", "y", "z", "intensity"};

// Byte offsets of x, y, z, intensity in one point record.
struct Layout {
  std::uint32_t offset[4] = {};
  bool packed = false;  // offsets 0, 4, 8, 12 and point_step 16: one memcpy does it
};

Layout FindFields(const fs::path& file, const std::vector<CloudField>& fields,
                  std::uint32_t point_step) {
  Layout layout;
  std::string present;
  for (const CloudField& f : fields) present += (present.empty() ? "" : " ") + f.name;
  for (int i = 0; i < 4; ++i) {
    const CloudField* found = nullptr;
    for (const CloudField& f : fields)
      if (f.name == kFieldNames[i]) found = &f;
    if (found == nullptr) {
      FailFile(file, std::string("no '") + kFieldNames[i] +
                         "' field (fields present: " + (present.empty() ? "none" : present) +
                         "; need x y z intensity as float32)");
    }
    if (found->type != 'F' || found->size != 4 || found->count != 1)
      FailFile(file, std::string("field '") + kFieldNames[i] + "' is not a single float32");
    if (found->offset + 4 > point_step)
      FailFile(file, std::string("field '") + kFieldNames[i] + "' lies outside the point record");
    layout.offset[i] = found->offset;
  }
  layout.packed = point_step == 16 && layout.offset[0] == 0 && layout.offset[1] == 4 &&
                  layout.offset[2] == 8 && layout.offset[3] == 12;
  return layout;
}

void CheckReadable(const fs::path& file) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec || !fs::exists(status)) FailFile(file, "no such file");
  if (!fs::is_regular_file(status)) FailFile(file, "not a regular file");
  std::ifstream probe(file, std::ios::binary);
  if (!probe) FailFile(file, "cannot open the file for reading");
}

bool StartsWith(const fs::path& file, std::string_view magic) {
  std::ifstream in(file, std::ios::binary);
  std::string head(magic.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return in && head == magic;
}

}  // namespace

void CheckXyziFields(const fs::path& file, const std::vector<CloudField>& fields,
                     std::uint32_t point_step) {
  FindFields(file, fields, point_step);
}

void CopyXyzi(const fs::path& file, const std::vector<CloudField>& fields, std::uint32_t point_step,
              const std::uint8_t* data, std::size_t count, Frame& out) {
  const Layout layout = FindFields(file, fields, point_step);
  out.points.resize(count);
  if (count == 0) return;
  if (layout.packed) {
    std::memcpy(out.points.data(), data, count * sizeof(PointXYZI));
    return;
  }
  const std::uint8_t* record = data;
  for (PointXYZI& p : out.points) {
    float values[4];
    for (int k = 0; k < 4; ++k) std::memcpy(&values[k], record + layout.offset[k], 4);
    p = {values[0], values[1], values[2], values[3]};
    record += point_step;
  }
}

#ifndef ETDE_IO_HAVE_PLY
// Built without PCL (the on-board build, ETDE_ONBOARD_ONLY): recordings are PCD there.
void ReadPly(const fs::path& file, Frame&) {
  FailFile(file,
           "PLY is not supported in this build (no PCL: the on-board build reads PCD "
           "only); convert the recording to PCD on x86, e.g. with etde-sim --format "
           "pcd_binary, or read it with the x86 build");
}
void WritePly(const fs::path& file, const Frame&) {
  FailFile(file,
           "PLY is not supported in this build (no PCL: the on-board build writes PCD "
           "only); choose pcd_binary, pcd_ascii or pcd_binary_compressed");
}
#endif

}  // namespace detail

std::string_view CloudFormatName(CloudFormat format) {
  switch (format) {
    case CloudFormat::kPcdBinary:
      return "pcd_binary";
    case CloudFormat::kPcdAscii:
      return "pcd_ascii";
    case CloudFormat::kPcdBinaryCompressed:
      return "pcd_binary_compressed";
    case CloudFormat::kPly:
      return "ply";
  }
  return "pcd_binary";
}

CloudFormat ParseCloudFormat(std::string_view name) {
  for (CloudFormat f : {CloudFormat::kPcdBinary, CloudFormat::kPcdAscii,
                        CloudFormat::kPcdBinaryCompressed, CloudFormat::kPly}) {
    if (CloudFormatName(f) == name) return f;
  }
  throw ConfigError("cloud format '" + std::string(name) +
                    "' is not one of: pcd_binary, pcd_ascii, pcd_binary_compressed, ply");
}

std::string_view CloudFileExtension(CloudFormat format) {
  return format == CloudFormat::kPly ? "ply" : "pcd";
}

void WriteCloudFile(const std::filesystem::path& file, const Frame& frame, CloudFormat format) {
  if (frame.points.size() != static_cast<std::size_t>(frame.width) * frame.height) {
    detail::FailFile(file, "cannot write " + std::to_string(frame.points.size()) + " points as " +
                               std::to_string(frame.width) + "x" + std::to_string(frame.height));
  }
  if (format == CloudFormat::kPly) {
    detail::WritePly(file, frame);
  } else {
    detail::WritePcd(file, frame, format);
  }
}

void ReadCloudFile(const std::filesystem::path& file, Frame& out) {
  detail::CheckReadable(file);
  if (detail::FileSizeOf(file) == 0) detail::FailFile(file, "empty file");
  try {
    if (detail::StartsWith(file, "ply")) {
      detail::ReadPly(file, out);
    } else {
      detail::ReadPcd(file, out);
    }
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    detail::FailFile(file, std::string("cannot read the cloud: ") + e.what());
  }
}

}  // namespace etde::io
