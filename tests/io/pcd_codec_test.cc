// The PCD codec (tools/io/src/pcd_codec.cc, no PCL: what the ARM targets read recordings with)
// against PCL's own PCD reader and writer, bit for bit, for ascii, binary and binary_compressed:
// files PCL writes read the same through ReadCloudFile as through pcl::PCDReader, and files
// WriteCloudFile writes read back through pcl::PCDReader as the frame written. x86 only (PCL).
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "etde/frame.h"
#include "etde/io/cloud_file.h"

namespace etde::io {
namespace {

namespace fs = std::filesystem;

// Random points at full float precision, every 5th invalid (NaN), one -0 and one denormal.
Frame RandomFrame(std::uint32_t width, std::uint32_t height, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-5.0f, 5.0f);
  std::uniform_real_distribution<float> intensity(0.0f, 4096.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Frame f;
  f.width = width;
  f.height = height;
  f.points.resize(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    f.points[i] = i % 5 == 2 ? PointXYZI{nan, nan, nan, intensity(rng)}
                             : PointXYZI{coord(rng), coord(rng), coord(rng), intensity(rng)};
  }
  f.points[0].x = -0.0f;
  f.points[1].y = std::numeric_limits<float>::denorm_min();
  return f;
}

// A PCLPointCloud2 of `f` with extra fields around x y z intensity, in another order than ours
// (a foreign recorder's layout: ring uint16, then intensity, z, y, x, then a double time).
pcl::PCLPointCloud2 ForeignCloud(const Frame& f) {
  pcl::PCLPointCloud2 c;
  c.width = f.width;
  c.height = f.height;
  auto add = [&c](const char* name, std::uint32_t offset, std::uint8_t type) {
    pcl::PCLPointField field;
    field.name = name;
    field.offset = offset;
    field.datatype = type;
    field.count = 1;
    c.fields.push_back(field);
  };
  add("ring", 0, pcl::PCLPointField::UINT16);
  add("intensity", 2, pcl::PCLPointField::FLOAT32);
  add("z", 6, pcl::PCLPointField::FLOAT32);
  add("y", 10, pcl::PCLPointField::FLOAT32);
  add("x", 14, pcl::PCLPointField::FLOAT32);
  add("time", 18, pcl::PCLPointField::FLOAT64);
  c.point_step = 26;
  c.row_step = c.point_step * c.width;
  c.is_dense = false;
  c.data.resize(f.points.size() * c.point_step);
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    std::uint8_t* r = c.data.data() + i * c.point_step;
    const std::uint16_t ring = static_cast<std::uint16_t>(i % 16);
    const double time = 1e-6 * static_cast<double>(i);
    const PointXYZI& p = f.points[i];
    std::memcpy(r, &ring, 2);
    std::memcpy(r + 2, &p.intensity, 4);
    std::memcpy(r + 6, &p.z, 4);
    std::memcpy(r + 10, &p.y, 4);
    std::memcpy(r + 14, &p.x, 4);
    std::memcpy(r + 18, &time, 8);
  }
  return c;
}

pcl::PCLPointCloud2 OurCloud(const Frame& f) {
  pcl::PCLPointCloud2 c;
  c.width = f.width;
  c.height = f.height;
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (std::uint32_t i = 0; i < 4; ++i) {
    pcl::PCLPointField field;
    field.name = names[i];
    field.offset = 4 * i;
    field.datatype = pcl::PCLPointField::FLOAT32;
    field.count = 1;
    c.fields.push_back(field);
  }
  c.point_step = 16;
  c.row_step = 16 * c.width;
  c.is_dense = false;
  c.data.resize(f.points.size() * 16);
  std::memcpy(c.data.data(), f.points.data(), c.data.size());
  return c;
}

// x y z intensity of every point of a cloud PCL read, in our layout (PCL's field offsets).
std::vector<float> XyziOf(const pcl::PCLPointCloud2& c) {
  std::uint32_t offset[4] = {};
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (int k = 0; k < 4; ++k) {
    bool found = false;
    for (const pcl::PCLPointField& f : c.fields) {
      if (f.name == names[k]) {
        offset[k] = f.offset;
        found = true;
      }
    }
    EXPECT_TRUE(found) << names[k];
  }
  std::vector<float> values;
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) {
      float v;
      std::memcpy(&v, c.data.data() + i * c.point_step + offset[k], 4);
      values.push_back(v);
    }
  }
  return values;
}

std::vector<float> XyziOf(const Frame& f) {
  std::vector<float> values;
  for (const PointXYZI& p : f.points) values.insert(values.end(), {p.x, p.y, p.z, p.intensity});
  return values;
}

// Bitwise: NaN equals NaN of the same pattern, -0 differs from 0.
::testing::AssertionResult SameBits(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << a.size() << " values vs " << b.size();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i], &b[i], 4) != 0) {
      return ::testing::AssertionFailure()
             << "value " << i << " (point " << i / 4 << "): " << a[i] << " vs " << b[i];
    }
  }
  return ::testing::AssertionSuccess();
}

pcl::PCLPointCloud2 PclRead(const fs::path& file) {
  pcl::PCLPointCloud2 c;
  EXPECT_EQ(pcl::PCDReader().read(file.string(), c), 0) << file;
  return c;
}

class PcdCodec : public ::testing::TestWithParam<CloudFormat> {
 protected:
  void SetUp() override {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    dir_ = fs::temp_directory_path() / ("etde_pcd_codec_" + std::to_string(::getpid()) + "_" +
                                        std::string(CloudFormatName(GetParam())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  int PclWrite(const fs::path& file, const pcl::PCLPointCloud2& c) const {
    pcl::PCDWriter w;
    const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
    const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
    switch (GetParam()) {
      case CloudFormat::kPcdAscii:
        return w.writeASCII(file.string(), c, origin, orientation, 9);
      case CloudFormat::kPcdBinaryCompressed:
        return w.writeBinaryCompressed(file.string(), c, origin, orientation);
      default:
        return w.writeBinary(file.string(), c, origin, orientation);
    }
  }

  fs::path dir_;
};

TEST_P(PcdCodec, ReadsWhatPclWritesAsPclReadsIt) {
  for (auto [w, h] : {std::pair{64u, 48u}, std::pair{1000u, 1u}, std::pair{1u, 1u}}) {
    const Frame frame = RandomFrame(w, h, 7 + w);
    const fs::path file = dir_ / "pcl.pcd";
    ASSERT_EQ(PclWrite(file, OurCloud(frame)), 0);
    Frame ours;
    ReadCloudFile(file, ours);
    const pcl::PCLPointCloud2 theirs = PclRead(file);
    EXPECT_EQ(ours.width, theirs.width);
    EXPECT_EQ(ours.height, theirs.height);
    EXPECT_TRUE(SameBits(XyziOf(ours), XyziOf(theirs))) << w << "x" << h;
    EXPECT_TRUE(SameBits(XyziOf(ours), XyziOf(frame))) << w << "x" << h;
  }
}

TEST_P(PcdCodec, ReadsAForeignFieldLayoutAsPclReadsIt) {
  const Frame frame = RandomFrame(40, 30, 99);
  const fs::path file = dir_ / "foreign.pcd";
  ASSERT_EQ(PclWrite(file, ForeignCloud(frame)), 0);
  Frame ours;
  ReadCloudFile(file, ours);
  EXPECT_TRUE(SameBits(XyziOf(ours), XyziOf(PclRead(file))));
  EXPECT_TRUE(SameBits(XyziOf(ours), XyziOf(frame)));
}

TEST_P(PcdCodec, PclReadsWhatItWritesAsWritten) {
  for (auto [w, h] : {std::pair{64u, 48u}, std::pair{1000u, 1u}, std::pair{1u, 1u}}) {
    const Frame frame = RandomFrame(w, h, 3 + h);
    const fs::path file = dir_ / "ours.pcd";
    WriteCloudFile(file, frame, GetParam());
    const pcl::PCLPointCloud2 theirs = PclRead(file);
    EXPECT_EQ(theirs.width, w);
    EXPECT_EQ(theirs.height, h);
    EXPECT_TRUE(SameBits(XyziOf(theirs), XyziOf(frame))) << w << "x" << h;
  }
}

INSTANTIATE_TEST_SUITE_P(AllPcdEncodings, PcdCodec,
                         ::testing::Values(CloudFormat::kPcdAscii, CloudFormat::kPcdBinary,
                                           CloudFormat::kPcdBinaryCompressed),
                         [](const ::testing::TestParamInfo<CloudFormat>& info) {
                           return std::string(CloudFormatName(info.param));
                         });

}  // namespace
}  // namespace etde::io
