// The only translation unit that includes PCL (its headers compile slowly).
#include "etde/io/cloud_file.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "etde/io/errors.h"
#include "number_text.h"

namespace etde::io {

namespace {

namespace fs = std::filesystem;

constexpr const char* kFieldNames[4] = {"x", "y", "z", "intensity"};

[[noreturn]] void Fail(const fs::path& file, const std::string& what) {
  throw IoError(file.string() + ": " + what);
}

// PCL reports its own errors on stderr; ours (thrown as IoError) are more specific.
void SilencePcl() {
  static const bool silenced = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)silenced;
}

std::uintmax_t FileSize(const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) Fail(file, "cannot read the file size: " + ec.message());
  return size;
}

void CheckReadable(const fs::path& file) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec || !fs::exists(status)) Fail(file, "no such file");
  if (!fs::is_regular_file(status)) Fail(file, "not a regular file");
  std::ifstream probe(file, std::ios::binary);
  if (!probe) Fail(file, "cannot open the file for reading");
}

pcl::PCLPointCloud2 ToPcl(const Frame& frame) {
  pcl::PCLPointCloud2 cloud;
  cloud.width = frame.width;
  cloud.height = frame.height;
  for (std::uint32_t i = 0; i < 4; ++i) {
    pcl::PCLPointField field;
    field.name = kFieldNames[i];
    field.offset = 4 * i;
    field.datatype = pcl::PCLPointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.point_step = sizeof(PointXYZI);
  cloud.row_step = cloud.point_step * frame.width;
  cloud.is_bigendian = false;
  cloud.data.resize(frame.points.size() * sizeof(PointXYZI));
  if (!frame.points.empty()) std::memcpy(cloud.data.data(), frame.points.data(), cloud.data.size());
  cloud.is_dense = true;
  for (const PointXYZI& p : frame.points) {
    if (!p.valid()) {
      cloud.is_dense = false;
      break;
    }
  }
  return cloud;
}

// Byte offsets of x, y, z, intensity in one point; each must be a single float32.
struct Layout {
  std::uint32_t offset[4] = {};
  bool packed = false;  // offsets 0, 4, 8, 12 and point_step 16: one memcpy does it
};

Layout FindFields(const fs::path& file, const pcl::PCLPointCloud2& cloud) {
  Layout layout;
  std::string present;
  for (const pcl::PCLPointField& f : cloud.fields) present += (present.empty() ? "" : " ") + f.name;
  for (int i = 0; i < 4; ++i) {
    const pcl::PCLPointField* found = nullptr;
    for (const pcl::PCLPointField& f : cloud.fields)
      if (f.name == kFieldNames[i]) found = &f;
    if (found == nullptr) {
      Fail(file, std::string("no '") + kFieldNames[i] + "' field (fields present: " +
                     (present.empty() ? "none" : present) + "; need x y z intensity as float32)");
    }
    if (found->datatype != pcl::PCLPointField::FLOAT32 || found->count != 1)
      Fail(file, std::string("field '") + kFieldNames[i] + "' is not a single float32");
    if (found->offset + 4 > cloud.point_step)
      Fail(file, std::string("field '") + kFieldNames[i] + "' lies outside the point record");
    layout.offset[i] = found->offset;
  }
  layout.packed = cloud.point_step == 16 && layout.offset[0] == 0 && layout.offset[1] == 4 &&
                  layout.offset[2] == 8 && layout.offset[3] == 12;
  return layout;
}

void CopyPoints(const fs::path& file, const pcl::PCLPointCloud2& cloud, std::size_t expected,
                Frame& out) {
  const Layout layout = FindFields(file, cloud);
  const std::size_t count = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (count != expected) {
    Fail(file, "holds " + std::to_string(count) + " points where the header declares " +
                   std::to_string(expected));
  }
  if (cloud.data.size() != count * cloud.point_step) {
    Fail(file, "point data is " + std::to_string(cloud.data.size()) + " bytes, expected " +
                   std::to_string(count * cloud.point_step) + " (truncated or corrupt)");
  }
  out.width = cloud.width;
  out.height = cloud.height;
  out.points.resize(count);
  if (count == 0) return;
  if (layout.packed) {
    std::memcpy(out.points.data(), cloud.data.data(), cloud.data.size());
    return;
  }
  const std::uint8_t* record = cloud.data.data();
  for (PointXYZI& p : out.points) {
    float values[4];
    for (int k = 0; k < 4; ++k) std::memcpy(&values[k], record + layout.offset[k], 4);
    p = {values[0], values[1], values[2], values[3]};
    record += cloud.point_step;
  }
}

// PCL's ASCII reader turns an unparsable token into 0 and a missing line into nothing, so the
// body is checked here: exactly `points` non-empty lines of `tokens` numbers (or nan) each.
void CheckAsciiBody(const fs::path& file, std::size_t data_offset, std::size_t points,
                    std::size_t tokens) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(data_offset));
  if (!in) Fail(file, "cannot seek to the point data");
  std::string line;
  std::size_t lines = 0;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::string_view rest = detail::TrimSpace(line);
    if (rest.empty()) continue;
    ++lines;
    std::size_t found = 0;
    while (!rest.empty()) {
      const std::size_t end = rest.find_first_of(" \t");
      const std::string_view token = rest.substr(0, end);
      const bool is_nan = token == "nan" || token == "NaN" || token == "-nan" || token == "NAN";
      if (!is_nan && !detail::ParseNumber<double>(token)) {
        Fail(file, "point data line " + std::to_string(line_number) + ": '" + std::string(token) +
                       "' is not a number");
      }
      ++found;
      rest =
          end == std::string_view::npos ? std::string_view() : detail::TrimSpace(rest.substr(end));
    }
    if (found != tokens) {
      Fail(file, "point data line " + std::to_string(line_number) + ": " + std::to_string(found) +
                     " values, expected " + std::to_string(tokens));
    }
  }
  if (lines != points) {
    Fail(file, "holds " + std::to_string(lines) + " point lines where the header declares " +
                   std::to_string(points) + " (truncated?)");
  }
}

void ReadPcd(const fs::path& file, Frame& out) {
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int data_type = 0;
  unsigned int data_idx = 0;
  if (reader.readHeader(file.string(), header, origin, orientation, version, data_type, data_idx) <
      0) {
    Fail(file, "not a valid PCD file (the header could not be parsed)");
  }
  if (header.fields.empty()) Fail(file, "not a valid PCD file (no FIELDS line in the header)");
  FindFields(file, header);
  const std::size_t points = static_cast<std::size_t>(header.width) * header.height;
  const std::size_t body = points * header.point_step;
  const std::uintmax_t size = FileSize(file);
  if (data_type == 1) {  // binary: the body follows the header, point after point
    // Trailing bytes are accepted: PCL 1.13's own PCLPointCloud2 writer pads files by a page.
    if (size < data_idx + body) {
      Fail(file, "binary point data is " +
                     std::to_string(size - std::min<std::uintmax_t>(size, data_idx)) +
                     " bytes, the header declares " + std::to_string(points) +
                     " points = " + std::to_string(body) + " bytes (truncated)");
    }
  } else if (data_type == 2) {  // binary_compressed: two uint32 sizes, then LZF data
    std::uint32_t sizes[2] = {0, 0};
    std::ifstream in(file, std::ios::binary);
    in.seekg(data_idx);
    in.read(reinterpret_cast<char*>(sizes), sizeof sizes);
    if (!in) Fail(file, "compressed point data is missing (truncated)");
    if (sizes[1] != body) {
      Fail(file, "compressed data expands to " + std::to_string(sizes[1]) +
                     " bytes, the header declares " + std::to_string(body) + " (corrupt)");
    }
    if (size < data_idx + 8ull + sizes[0]) {
      Fail(file, "compressed point data is " + std::to_string(size - data_idx - 8) +
                     " bytes, expected " + std::to_string(sizes[0]) + " (truncated)");
    }
  } else {
    std::size_t tokens = 0;
    for (const pcl::PCLPointField& f : header.fields) tokens += f.count;
    CheckAsciiBody(file, data_idx, points, tokens);
  }
  pcl::PCLPointCloud2 cloud;
  if (reader.read(file.string(), cloud, origin, orientation, version) < 0)
    Fail(file, "PCL could not read the point data (corrupt file)");
  CopyPoints(file, cloud, points, out);
}

// Sizes of PLY scalar types.
std::size_t PlyTypeSize(std::string_view type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// For binary PLY, the least size the file can have: header + every element's fixed-size
// records (list properties count their length byte only). PCL's PLY reader does not notice a
// file cut short inside the vertex data, so this is checked here.
void CheckPlySize(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || detail::TrimSpace(line) != "ply")
    Fail(file, "not a PLY file (no 'ply' magic line)");
  bool binary = false;
  std::uintmax_t least = 0;
  std::uintmax_t count = 0;
  bool header_done = false;
  while (std::getline(in, line)) {
    std::istringstream words{std::string(detail::TrimSpace(line))};
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      std::string kind;
      words >> kind;
      binary = kind != "ascii";
    } else if (keyword == "element") {
      std::string name;
      words >> name >> count;
    } else if (keyword == "property") {
      std::string type;
      words >> type;
      if (type == "list") {
        std::string length_type;
        words >> length_type;
        least += count * PlyTypeSize(length_type);
      } else {
        least += count * PlyTypeSize(type);
      }
    } else if (keyword == "end_header") {
      header_done = true;
      break;
    }
  }
  if (!header_done) Fail(file, "PLY header has no end_header line (truncated or corrupt)");
  if (!binary) return;
  const std::uintmax_t header_size = static_cast<std::uintmax_t>(in.tellg());
  const std::uintmax_t size = FileSize(file);
  if (size < header_size + least) {
    Fail(file, "binary PLY data is " + std::to_string(size - header_size) +
                   " bytes, the header declares at least " + std::to_string(least) +
                   " (truncated)");
  }
}

void ReadPly(const fs::path& file, Frame& out) {
  CheckPlySize(file);
  pcl::PLYReader reader;
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int result = -1;
  try {
    result = reader.read(file.string(), cloud, origin, orientation, version);
  } catch (const std::exception& e) {
    Fail(file, std::string("PCL could not read the PLY file: ") + e.what());
  }
  if (result < 0) Fail(file, "not a valid PLY file (PCL could not read it)");
  CopyPoints(file, cloud, static_cast<std::size_t>(cloud.width) * cloud.height, out);
}

// PCL 1.13 writes PCLPointCloud2 binary PCD files a page longer than their data (zero padding);
// cut that off so a recording's files are exactly header + data.
void TrimPcdPadding(const fs::path& file, CloudFormat format) {
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int data_type = 0;
  unsigned int data_idx = 0;
  if (pcl::PCDReader().readHeader(file.string(), header, origin, orientation, version, data_type,
                                  data_idx) < 0) {
    Fail(file, "cannot read back the header just written");
  }
  std::uintmax_t end =
      data_idx + static_cast<std::uintmax_t>(header.width) * header.height * header.point_step;
  if (format == CloudFormat::kPcdBinaryCompressed) {
    std::uint32_t sizes[2] = {0, 0};
    std::ifstream in(file, std::ios::binary);
    in.seekg(data_idx);
    in.read(reinterpret_cast<char*>(sizes), sizeof sizes);
    if (!in) Fail(file, "cannot read back the compressed data just written");
    end = data_idx + 8ull + sizes[0];
  }
  std::error_code ec;
  if (FileSize(file) > end) fs::resize_file(file, end, ec);
  if (ec) Fail(file, "cannot trim the file: " + ec.message());
}

bool StartsWith(const fs::path& file, std::string_view magic) {
  std::ifstream in(file, std::ios::binary);
  std::string head(magic.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return in && head == magic;
}

}  // namespace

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

void WriteCloudFile(const fs::path& file, const Frame& frame, CloudFormat format) {
  SilencePcl();
  if (frame.points.size() != static_cast<std::size_t>(frame.width) * frame.height) {
    Fail(file, "cannot write " + std::to_string(frame.points.size()) + " points as " +
                   std::to_string(frame.width) + "x" + std::to_string(frame.height));
  }
  const pcl::PCLPointCloud2 cloud = ToPcl(frame);
  const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int result = -1;
  try {
    switch (format) {
      case CloudFormat::kPcdBinary:
        result = pcl::PCDWriter().writeBinary(file.string(), cloud, origin, orientation);
        break;
      case CloudFormat::kPcdAscii:
        // 9 significant digits give every float32 back exactly.
        result = pcl::PCDWriter().writeASCII(file.string(), cloud, origin, orientation, 9);
        break;
      case CloudFormat::kPcdBinaryCompressed:
        result = pcl::PCDWriter().writeBinaryCompressed(file.string(), cloud, origin, orientation);
        break;
      case CloudFormat::kPly:
        result = pcl::PLYWriter().writeBinary(file.string(), cloud, origin, orientation, true);
        break;
    }
  } catch (const std::exception& e) {
    Fail(file, std::string("cannot write the cloud: ") + e.what());
  }
  if (result < 0) Fail(file, "cannot write the cloud (PCL error; is the directory writable?)");
  if (format == CloudFormat::kPcdBinary || format == CloudFormat::kPcdBinaryCompressed)
    TrimPcdPadding(file, format);
}

void ReadCloudFile(const fs::path& file, Frame& out) {
  SilencePcl();
  CheckReadable(file);
  if (FileSize(file) == 0) Fail(file, "empty file");
  try {
    if (StartsWith(file, "ply")) {
      ReadPly(file, out);
    } else {
      ReadPcd(file, out);
    }
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    Fail(file, std::string("cannot read the cloud: ") + e.what());
  }
}

}  // namespace etde::io
