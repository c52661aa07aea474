// PLY through PCL (the only translation unit of etde_io that includes PCL; built where PCL is,
// x86: ETDE_IO_HAVE_PLY). PCD needs no PCL (pcd_codec.cc).
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/ply_io.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "cloud_codec.h"
#include "etde/io/errors.h"
#include "number_text.h"

namespace etde::io::detail {

namespace {

namespace fs = std::filesystem;

// PCL reports its own errors on stderr; ours (thrown as IoError) are more specific.
void SilencePcl() {
  static const bool silenced = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)silenced;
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
  if (!std::getline(in, line) || TrimSpace(line) != "ply")
    FailFile(file, "not a PLY file (no 'ply' magic line)");
  bool binary = false;
  std::uintmax_t least = 0;
  std::uintmax_t count = 0;
  bool header_done = false;
  std::string element;  // the element the properties that follow belong to
  while (std::getline(in, line)) {
    std::istringstream words{std::string(TrimSpace(line))};
    std::string keyword;
    words >> keyword;
    // PCL 1.13 asserts (aborts) on an obj_info line that does not start the line (tests/fuzz).
    if (keyword == "obj_info" && line.rfind("obj_info", 0) != 0)
      FailFile(file, "PLY obj_info line does not start its line (corrupt header)");
    if (keyword == "format") {
      std::string kind;
      words >> kind;
      binary = kind != "ascii";
    } else if (keyword == "element") {
      // Every record takes at least a byte, in ascii or binary: a count beyond the file's size
      // (or negative: PCL 1.13 reads "-74" as a huge count and allocates for it, found by
      // tests/fuzz, target ply) is a corrupt header, refused before PCL allocates.
      std::string digits;
      words >> element >> digits;
      const bool number = !digits.empty() && digits.size() <= 19 &&
                          digits.find_first_not_of("0123456789") == std::string::npos;
      count = number ? std::stoull(digits) : 0;
      if (!number || count > FileSizeOf(file))
        FailFile(file, "PLY element '" + element + "' has a count '" + digits +
                           "' that is not a whole number of records the file can hold "
                           "(corrupt header)");
    } else if (keyword == "property") {
      std::string type;
      words >> type;
      // PCL 1.13 asserts (aborts the process) on a list property of the vertex element
      // (found by tests/fuzz, target ply): refused here with a message instead.
      if (type == "list" && element == "vertex")
        FailFile(file, "PLY vertex element has a list property (not a point cloud we read)");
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
  if (!header_done) FailFile(file, "PLY header has no end_header line (truncated or corrupt)");
  if (!binary) return;
  const std::uintmax_t header_size = static_cast<std::uintmax_t>(in.tellg());
  const std::uintmax_t size = FileSizeOf(file);
  if (size < header_size + least) {
    FailFile(file, "binary PLY data is " + std::to_string(size - header_size) +
                       " bytes, the header declares at least " + std::to_string(least) +
                       " (truncated)");
  }
}

char TypeOf(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::FLOAT32:
    case pcl::PCLPointField::FLOAT64:
      return 'F';
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::INT32:
      return 'I';
    default:
      return 'U';
  }
}

}  // namespace

void ReadPly(const fs::path& file, Frame& out) {
  SilencePcl();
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
    FailFile(file, std::string("PCL could not read the PLY file: ") + e.what());
  }
  if (result < 0) FailFile(file, "not a valid PLY file (PCL could not read it)");
  std::vector<CloudField> fields;
  for (const pcl::PCLPointField& f : cloud.fields) {
    fields.push_back({f.name, TypeOf(f.datatype),
                      static_cast<std::uint32_t>(pcl::getFieldSize(f.datatype)), f.count,
                      f.offset});
  }
  const std::size_t count = static_cast<std::size_t>(cloud.width) * cloud.height;
  // A frame has points; PCL's writer refuses an empty cloud too, so no PLY of ours is empty.
  if (count == 0) FailFile(file, "PLY file has no points (width × height is 0): not a frame");
  if (cloud.data.size() != count * cloud.point_step) {
    FailFile(file, "point data is " + std::to_string(cloud.data.size()) + " bytes, expected " +
                       std::to_string(count * cloud.point_step) + " (truncated or corrupt)");
  }
  out.width = cloud.width;
  out.height = cloud.height;
  CopyXyzi(file, fields, cloud.point_step, cloud.data.data(), count, out);
}

void WritePly(const fs::path& file, const Frame& frame) {
  SilencePcl();
  pcl::PCLPointCloud2 cloud;
  cloud.width = frame.width;
  cloud.height = frame.height;
  constexpr const char* kNames[4] = {"x", "y", "z", "intensity"};
  for (std::uint32_t i = 0; i < 4; ++i) {
    pcl::PCLPointField field;
    field.name = kNames[i];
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
  int result = -1;
  try {
    result = pcl::PLYWriter().writeBinary(file.string(), cloud, Eigen::Vector4f::Zero(),
                                          Eigen::Quaternionf::Identity(), true);
  } catch (const std::exception& e) {
    FailFile(file, std::string("cannot write the cloud: ") + e.what());
  }
  if (result < 0) FailFile(file, "cannot write the cloud (PCL error; is the directory writable?)");
}

}  // namespace etde::io::detail
