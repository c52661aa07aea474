// Recording I/O: write → read round trips for every cloud format, organized and not, NaN kept;
// optical ↔ camera conversion; and missing, truncated or corrupt files and bad frames.csv rows
// give an IoError naming the file, never a crash or an empty frame.
#include "etde/io/recording.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "etde/io/errors.h"

namespace etde::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Every format this build writes and reads: PLY needs PCL, which the on-board build
// (ETDE_ONBOARD_ONLY) has not (then PlyIsRefusedWithAClearError).
const std::vector<CloudFormat> kFormats = {CloudFormat::kPcdBinary, CloudFormat::kPcdAscii,
                                           CloudFormat::kPcdBinaryCompressed,
#ifdef ETDE_IO_HAVE_PLY
                                           CloudFormat::kPly
#endif
};

// A frame with random points (full float precision), every 7th point invalid (NaN).
Frame MakeFrame(std::uint32_t width, std::uint32_t height, std::uint64_t index) {
  std::mt19937 rng(static_cast<std::uint32_t>(1234 + index));
  std::uniform_real_distribution<float> coord(-3.0f, 3.0f);
  std::uniform_real_distribution<float> intensity(0.0f, 4000.0f);
  Frame f;
  f.width = width;
  f.height = height;
  f.points.resize(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    if (i % 7 == 3) {
      f.points[i] = {kNaN, kNaN, kNaN, intensity(rng)};
    } else {
      f.points[i] = {coord(rng), coord(rng), coord(rng), intensity(rng)};
    }
  }
  f.meta.index = index;
  f.meta.odometer_m = 0.1 * static_cast<double>(index) + 1.0 / 3.0;
  f.meta.gravity = Eigen::Vector3d(0.1, 0.2 * static_cast<double>(index), 1.0).normalized();
  f.meta.has_stamp = index % 2 == 0;
  f.meta.stamp_ns = f.meta.has_stamp ? 1'700'000'000'000'000'000LL + 100'000'000LL * index : 0;
  return f;
}

// Bitwise equal floats, so NaN equals NaN and -0 differs from 0.
bool SameFloat(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

::testing::AssertionResult SamePoints(const Frame& a, const Frame& b) {
  if (a.width != b.width || a.height != b.height || a.points.size() != b.points.size()) {
    return ::testing::AssertionFailure()
           << "size " << a.width << "x" << a.height << " vs " << b.width << "x" << b.height;
  }
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const PointXYZI& p = a.points[i];
    const PointXYZI& q = b.points[i];
    const bool same =
        p.valid() == q.valid() && SameFloat(p.intensity, q.intensity) &&
        (!p.valid() || (SameFloat(p.x, q.x) && SameFloat(p.y, q.y) && SameFloat(p.z, q.z)));
    if (!same) {
      return ::testing::AssertionFailure()
             << "point " << i << ": (" << p.x << " " << p.y << " " << p.z << " " << p.intensity
             << ") vs (" << q.x << " " << q.y << " " << q.z << " " << q.intensity << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    dir_ = fs::temp_directory_path() / ("etde_rec_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string ReadText(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static void WriteText(const fs::path& file, const std::string& text) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  }
  // The IoError message `body` throws; fails the test when it throws nothing.
  template <typename Body>
  static std::string IoErrorOf(Body&& body) {
    try {
      body();
    } catch (const IoError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no IoError";
    return {};
  }

  fs::path dir_;
};

// --------------------------------------------------------------------------------------------
// Round trips

using RoundTripParam = std::tuple<CloudFormat, bool /*organized*/>;
class RoundTrip : public TempDir, public ::testing::WithParamInterface<RoundTripParam> {};

TEST_P(RoundTrip, WriteThenReadGivesTheSameFrames) {
  const auto [format, organized] = GetParam();
  const std::uint32_t width = organized ? 64 : 64 * 48;
  const std::uint32_t height = organized ? 48 : 1;
  std::vector<Frame> written;
  {
    RecordingWriter writer(dir_, format);
    for (std::uint64_t i : {0, 1, 5}) {
      written.push_back(MakeFrame(width, height, i));
      writer.Write(written.back());
    }
    writer.Close();
  }
  RecordingReader reader(dir_);
  ASSERT_EQ(reader.size(), written.size());
  Frame frame;
  for (std::size_t i = 0; i < written.size(); ++i) {
    reader.Read(i, frame);
    EXPECT_TRUE(SamePoints(frame, written[i])) << "frame " << i;
    EXPECT_EQ(frame.organized(), organized);
    EXPECT_EQ(frame.meta.index, written[i].meta.index);
    EXPECT_EQ(frame.meta.odometer_m, written[i].meta.odometer_m);
    EXPECT_EQ(frame.meta.has_stamp, written[i].meta.has_stamp);
    EXPECT_EQ(frame.meta.stamp_ns, written[i].meta.stamp_ns);
    EXPECT_NEAR((frame.meta.gravity - written[i].meta.gravity).norm(), 0.0, 1e-15);
    EXPECT_EQ(reader.file(i), (dir_ / ("frame_00000" + std::to_string(written[i].meta.index) + "." +
                                       std::string(CloudFileExtension(format))))
                                  .string());
  }
}

INSTANTIATE_TEST_SUITE_P(AllFormats, RoundTrip,
                         ::testing::Combine(::testing::ValuesIn(kFormats), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<RoundTripParam>& info) {
                           return std::string(CloudFormatName(std::get<0>(info.param))) +
                                  (std::get<1>(info.param) ? "_organized" : "_unorganized");
                         });

TEST_F(TempDir, AllInvalidFrameKeepsItsSize) {
  Frame f = MakeFrame(8, 6, 0);
  for (PointXYZI& p : f.points) p = {kNaN, kNaN, kNaN, 0.0f};
  for (CloudFormat format : kFormats) {
    const fs::path file = dir_ / ("all_nan." + std::string(CloudFileExtension(format)));
    WriteCloudFile(file, f, format);
    Frame back;
    ReadCloudFile(file, back);
    EXPECT_TRUE(SamePoints(back, f)) << CloudFormatName(format);
  }
}

TEST_F(TempDir, ReadReusesThePointBuffer) {
  {
    RecordingWriter writer(dir_);
    writer.Write(MakeFrame(16, 12, 0));
    writer.Write(MakeFrame(16, 12, 1));
    writer.Close();
  }
  RecordingReader reader(dir_);
  Frame frame;
  reader.Read(0, frame);
  const PointXYZI* buffer = frame.points.data();
  reader.Read(1, frame);
  EXPECT_EQ(frame.points.data(), buffer);
  EXPECT_EQ(frame.meta.index, 1u);
}

TEST_F(TempDir, ARecordingIsCompleteOnlyAfterClose) {
  RecordingWriter writer(dir_);
  writer.Write(MakeFrame(4, 3, 0));
  writer.Write(MakeFrame(4, 3, 1));
  // Not closed (a recorder that crashed or was killed now): both frames and their rows are on
  // disk, but a reader (another process) refuses the recording, saying why.
  EXPECT_TRUE(fs::exists(dir_ / "frame_000001.pcd"));
  EXPECT_FALSE(fs::exists(dir_ / "frame_000001.pcd.partial"));
  EXPECT_FALSE(fs::exists(dir_ / "frames.csv"));
  EXPECT_THAT(IoErrorOf([&] { RecordingReader reader(dir_); }),
              HasSubstr("incomplete recording: frames.csv.partial but no frames.csv"));
  writer.Close();
  RecordingReader reader(dir_);
  EXPECT_EQ(reader.size(), 2u);
  EXPECT_FALSE(fs::exists(dir_ / "frames.csv.partial"));
}

TEST_F(TempDir, AWriterDestroyedWithoutCloseLeavesAnIncompleteRecording) {
  {
    RecordingWriter writer(dir_);
    writer.Write(MakeFrame(4, 3, 0));
  }  // as when an exception unwinds the recorder
  EXPECT_THAT(IoErrorOf([&] { RecordingReader reader(dir_); }), HasSubstr("incomplete recording"));
}

TEST_F(TempDir, RecordingAgainRemovesTheOldFramesCsvFirst) {
  {
    RecordingWriter writer(dir_);
    writer.Write(MakeFrame(4, 3, 0));
    writer.Close();
  }
  RecordingWriter again(dir_);
  again.Write(MakeFrame(4, 3, 0));
  // Until the new recording is closed, the old frames.csv must not make it look complete.
  EXPECT_THAT(IoErrorOf([&] { RecordingReader reader(dir_); }), HasSubstr("incomplete recording"));
}

TEST_F(TempDir, WriterRejectsNonIncreasingIndex) {
  RecordingWriter writer(dir_);
  writer.Write(MakeFrame(4, 3, 2));
  EXPECT_THAT(IoErrorOf([&] { writer.Write(MakeFrame(4, 3, 2)); }),
              HasSubstr("frame index 2 does not increase"));
}

// --------------------------------------------------------------------------------------------
// Optical ↔ camera (docs/conventions.md: X_C = z_O, Y_C = x_O, Z_C = y_O)

TEST_F(TempDir, OpticalRecordingIsConvertedToCameraOnRead) {
  // Hand-made optical-frame recording: a point 2 m ahead (z_O), 0.5 m right (x_O), 0.25 m down
  // (y_O); gravity straight down in the optical frame is +y_O.
  Frame optical;
  optical.width = 2;
  optical.height = 1;
  optical.points = {{0.5f, 0.25f, 2.0f, 7.0f}, {kNaN, kNaN, kNaN, 1.0f}};
  WriteCloudFile(dir_ / "a.pcd", optical, CloudFormat::kPcdBinary);
  WriteText(dir_ / "frames.csv",
            "index,file,odometer_m,gravity_x,gravity_y,gravity_z\n0,a.pcd,3.5,0,9.81,0\n");
  RecordingReader reader(dir_, PointFrame::kOptical);
  Frame frame;
  reader.Read(0, frame);
  ASSERT_EQ(frame.size(), 2u);
  EXPECT_EQ(frame.points[0].x, 2.0f);   // forward
  EXPECT_EQ(frame.points[0].y, 0.5f);   // right
  EXPECT_EQ(frame.points[0].z, 0.25f);  // down
  EXPECT_EQ(frame.points[0].intensity, 7.0f);
  EXPECT_FALSE(frame.points[1].valid());
  EXPECT_EQ(frame.meta.gravity, Eigen::Vector3d(0, 0, 1));  // +Z_C, normalised
  EXPECT_EQ(frame.meta.odometer_m, 3.5);

  // The same directory read as camera-frame data is taken literally.
  RecordingReader literal(dir_, PointFrame::kCamera);
  literal.Read(0, frame);
  EXPECT_EQ(frame.points[0].x, 0.5f);
  EXPECT_EQ(frame.meta.gravity, Eigen::Vector3d(0, 1, 0));
}

#ifdef ETDE_IO_HAVE_PLY
TEST_F(TempDir, WritingInOpticalStoresOpticalAndReadsBackCamera) {
  Frame camera = MakeFrame(8, 6, 0);
  camera.points[0] = {2.0f, 0.5f, 0.25f, 3.0f};  // X forward, Y right, Z down
  camera.meta.gravity = Eigen::Vector3d(0, 0, 1);
  {
    RecordingWriter writer(dir_, CloudFormat::kPly, PointFrame::kOptical);
    writer.Write(camera);
    writer.Close();
  }
  Frame raw;
  ReadCloudFile(dir_ / "frame_000000.ply", raw);
  EXPECT_EQ(raw.points[0].x, 0.5f);   // x_O = Y_C
  EXPECT_EQ(raw.points[0].y, 0.25f);  // y_O = Z_C
  EXPECT_EQ(raw.points[0].z, 2.0f);   // z_O = X_C
  EXPECT_THAT(ReadText(dir_ / "frames.csv"),
              HasSubstr(",frame_000000.ply,0.3333333333333333,0,1,0,"));

  RecordingReader reader(dir_, PointFrame::kOptical);
  Frame back;
  reader.Read(0, back);
  EXPECT_TRUE(SamePoints(back, camera));
  EXPECT_EQ(back.meta.gravity, camera.meta.gravity);
}
#endif  // ETDE_IO_HAVE_PLY

// --------------------------------------------------------------------------------------------
// Bad cloud files

class BadCloud : public TempDir {
 protected:
  fs::path Good(CloudFormat format, const std::string& name) {
    const fs::path file = dir_ / name;
    WriteCloudFile(file, MakeFrame(64, 48, 0), format);
    return file;
  }
  static void Truncate(const fs::path& file, std::uintmax_t keep) { fs::resize_file(file, keep); }
  std::string ReadError(const fs::path& file) {
    return IoErrorOf([&] {
      Frame f;
      ReadCloudFile(file, f);
    });
  }
};

TEST_F(BadCloud, MissingAndEmptyFiles) {
  EXPECT_THAT(ReadError(dir_ / "absent.pcd"), HasSubstr("absent.pcd: no such file"));
  WriteText(dir_ / "empty.pcd", "");
  EXPECT_THAT(ReadError(dir_ / "empty.pcd"), HasSubstr("empty.pcd: empty file"));
  EXPECT_THAT(ReadError(dir_), HasSubstr("not a regular file"));
}

TEST_F(BadCloud, GarbageIsNotAPcd) {
  WriteText(dir_ / "garbage.pcd", "this is not a point cloud\n\x01\x02\x03");
  EXPECT_THAT(ReadError(dir_ / "garbage.pcd"), HasSubstr("garbage.pcd: not a valid PCD file"));
}

TEST_F(BadCloud, TruncatedBinaryPcd) {
  const fs::path file = Good(CloudFormat::kPcdBinary, "cut.pcd");
  const auto size = fs::file_size(file);
  for (std::uintmax_t keep : {size - 1, size / 2, std::uintmax_t{300}, std::uintmax_t{40}}) {
    Truncate(file, keep);
    const std::string e = ReadError(file);
    EXPECT_THAT(e, HasSubstr(file.string() + ": ")) << keep;
    EXPECT_TRUE(e.find("truncated") != std::string::npos ||
                e.find("not a valid") != std::string::npos)
        << e;
  }
}

TEST_F(BadCloud, PaddedBinaryPcdIsRead) {
  // PCL 1.13 itself pads binary PCD files (by a page); such files are valid.
  const fs::path file = Good(CloudFormat::kPcdBinary, "long.pcd");
  std::ofstream(file, std::ios::binary | std::ios::app) << std::string(4096, '\0');
  Frame f;
  ReadCloudFile(file, f);
  EXPECT_TRUE(SamePoints(f, MakeFrame(64, 48, 0)));
}

TEST_F(BadCloud, TruncatedCompressedPcd) {
  const fs::path file = Good(CloudFormat::kPcdBinaryCompressed, "cut.pcd");
  const auto size = fs::file_size(file);
  Truncate(file, size - 10);
  EXPECT_THAT(ReadError(file), HasSubstr("cut.pcd: compressed point data is"));
}

TEST_F(BadCloud, CorruptCompressedPcd) {
  const fs::path file = Good(CloudFormat::kPcdBinaryCompressed, "bad.pcd");
  std::string text = ReadText(file);
  const std::size_t data = text.find("DATA binary_compressed\n") + 23;
  for (std::size_t i = data + 8; i < text.size(); i += 3) text[i] = static_cast<char>(0xff);
  WriteText(file, text);
  EXPECT_THAT(ReadError(file), HasSubstr("bad.pcd: "));
}

TEST_F(BadCloud, TruncatedAndCorruptAsciiPcd) {
  const fs::path file = Good(CloudFormat::kPcdAscii, "ascii.pcd");
  const std::string text = ReadText(file);
  WriteText(file, text.substr(0, text.size() * 2 / 3));
  EXPECT_THAT(ReadError(file), HasSubstr("ascii.pcd: point data line"));   // cut mid-line
  WriteText(file, text.substr(0, text.rfind('\n', text.size() - 2) + 1));  // one line short
  EXPECT_THAT(ReadError(file), HasSubstr("ascii.pcd: holds 3071 point lines where the header "
                                         "declares 3072"));
  std::string corrupt = text;
  corrupt[corrupt.find("DATA ascii\n") + 11] = '#';
  WriteText(file, corrupt);
  EXPECT_THAT(ReadError(file), HasSubstr("is not a number"));
}

// Headers the fuzzer (tests/fuzz, target pcd; the inputs are in tests/fuzz/regressions/pcd)
// found to crash the reader or make it allocate gigabytes: each is now an IoError naming the
// problem, found before any allocation the file's size does not justify.
std::string PcdHeader(const std::string& fields, const std::string& size, const std::string& type,
                      const std::string& count, std::uint64_t width, const std::string& data) {
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type + "\nCOUNT " +
         count + "\nWIDTH " + std::to_string(width) + "\nHEIGHT 1\nPOINTS " +
         std::to_string(width) + "\nDATA " + data + "\n";
}

TEST_F(BadCloud, AsciiValueBeyondFloat32IsAnErrorNotGarbage) {
  // 1e300 is a double but no float32: the reader once stored an empty optional's bytes.
  WriteText(
      dir_ / "big.pcd",
      PcdHeader("x y z intensity", "4 4 4 4", "F F F F", "1 1 1 1", 1, "ascii") + "1e300 0 0 1\n");
  EXPECT_THAT(ReadError(dir_ / "big.pcd"),
              HasSubstr("big.pcd: point data line 1: '1e300' is not a number within the range "
                        "of a float32 field"));
  // In a double field the same value is fine (and skipped).
  WriteText(dir_ / "double.pcd",
            PcdHeader("x y z intensity d", "4 4 4 4 8", "F F F F F", "1 1 1 1 1", 1, "ascii") +
                "1 2 3 4 1e300\n");
  Frame f;
  ReadCloudFile(dir_ / "double.pcd", f);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f.points[0].z, 3.0f);
}

TEST_F(BadCloud, AsciiHeaderDeclaringMorePointsThanTheFileCanHold) {
  WriteText(dir_ / "huge.pcd",
            PcdHeader("x y z intensity", "4 4 4 4", "F F F F", "1 1 1 1", 268435456, "ascii") +
                "1 2 3 4\n");
  EXPECT_THAT(ReadError(dir_ / "huge.pcd"),
              HasSubstr("huge.pcd: the header declares 268435456 points of 4 values, more than "
                        "the 8 bytes of point data can hold (truncated?)"));
}

TEST_F(BadCloud, PointRecordBeyond64KiBIsRejected) {
  // A padding field of 1073741823 × 4 bytes once wrapped the record size to 12 bytes and the
  // reader read 4 GB past its buffer.
  WriteText(dir_ / "wrap.pcd", PcdHeader("pad x y z intensity", "4 4 4 4 4", "U F F F F",
                                         "1073741823 1 1 1 1", 2, "binary") +
                                   std::string(64, '\0'));
  EXPECT_THAT(ReadError(dir_ / "wrap.pcd"),
              HasSubstr("wrap.pcd: not a valid PCD file (field 'pad' makes a point record of "
                        "4294967292 bytes (at most 65536))"));
}

TEST_F(BadCloud, CompressedSizeNoLzfStreamCanReach) {
  // 268435455 points of 16 bytes from 4 compressed bytes: 4 GB allocated before LZF failed.
  const std::uint32_t sizes[2] = {4, 268435455u * 16u};
  WriteText(dir_ / "lzf.pcd", PcdHeader("x y z intensity", "4 4 4 4", "F F F F", "1 1 1 1",
                                        268435455, "binary_compressed") +
                                  std::string(reinterpret_cast<const char*>(sizes), 8) +
                                  std::string(4, '\0'));
  EXPECT_THAT(ReadError(dir_ / "lzf.pcd"),
              HasSubstr("lzf.pcd: compressed data of 4 bytes cannot expand to 4294967280 "
                        "(corrupt)"));
}

TEST_F(BadCloud, CompressedPaddingIsLeftOut) {
  // Padding fields ("_") are not in PCL's compressed columns: a padding field of any size
  // added to the header of a compressed file leaves its points as they were.
  const fs::path file = Good(CloudFormat::kPcdBinaryCompressed, "pad.pcd");
  std::string text = ReadText(file);
  const auto replace = [&](const std::string& from, const std::string& to) {
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text.replace(text.find(from), from.size(), to);
  };
  replace("FIELDS x y z intensity", "FIELDS x _ y z intensity");
  replace("SIZE 4 4 4 4", "SIZE 4 4 4 4 4");
  replace("TYPE F F F F", "TYPE F U F F F");
  replace("COUNT 1 1 1 1", "COUNT 1 16000 1 1 1");
  WriteText(file, text);
  Frame f;
  ReadCloudFile(file, f);
  EXPECT_TRUE(SamePoints(f, MakeFrame(64, 48, 0)));
}

TEST_F(BadCloud, HeaderDeclaringMorePointsThanStored) {
  const fs::path file = Good(CloudFormat::kPcdBinary, "more.pcd");
  std::string text = ReadText(file);
  text.replace(text.find("POINTS 3072"), 11, "POINTS 3073");
  text.replace(text.find("WIDTH 64"), 8, "WIDTH 65");
  WriteText(file, text);
  EXPECT_THAT(ReadError(file), HasSubstr("more.pcd: "));
}

TEST_F(BadCloud, MissingIntensityField) {
  WriteText(dir_ / "xyz.pcd",
            "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n");
  EXPECT_THAT(ReadError(dir_ / "xyz.pcd"),
              HasSubstr("xyz.pcd: no 'intensity' field (fields present: x y z"));
  WriteText(dir_ / "double.pcd",
            "VERSION .7\nFIELDS x y z intensity\nSIZE 8 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
            "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3 4\n");
  EXPECT_THAT(ReadError(dir_ / "double.pcd"), HasSubstr("field 'x' is not a single float32"));
}

TEST_F(BadCloud, ForeignFieldOrderIsRead) {
  // Another tool's PCD with extra fields in another order is fine (fields found by name).
  WriteText(dir_ / "other.pcd",
            "VERSION .7\nFIELDS intensity ring z y x\nSIZE 4 4 4 4 4\nTYPE F F F F F\n"
            "COUNT 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
            "9 1 3 2 1\n8 2 nan nan nan\n");
  Frame f;
  ReadCloudFile(dir_ / "other.pcd", f);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f.points[0].x, 1.0f);
  EXPECT_EQ(f.points[0].y, 2.0f);
  EXPECT_EQ(f.points[0].z, 3.0f);
  EXPECT_EQ(f.points[0].intensity, 9.0f);
  EXPECT_FALSE(f.points[1].valid());
}

#ifdef ETDE_IO_HAVE_PLY
TEST_F(BadCloud, PlyVertexListPropertyIsRefusedNotAnAbort) {
  // PCL 1.13 aborts on a list property of the vertex element (found by tests/fuzz, target ply;
  // the input is tests/fuzz/regressions/ply/list_property_on_vertex).
  WriteText(dir_ / "list.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
            "property float z\nproperty float intensity\nproperty list uchar int idx\n"
            "end_header\n1 2 3 4 1 0\n");
  EXPECT_THAT(ReadError(dir_ / "list.ply"),
              HasSubstr("list.ply: PLY vertex element has a list property"));
}

TEST_F(BadCloud, PlyWithoutPointsIsRefused) {
  // An empty cloud read and then refused by PCL's writer (found by tests/fuzz, target ply; the
  // input is tests/fuzz/regressions/ply/no_vertices).
  WriteText(dir_ / "empty.ply",
            "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
            "property float z\nproperty float intensity\nend_header\n");
  EXPECT_THAT(ReadError(dir_ / "empty.ply"), HasSubstr("empty.ply: PLY file has no points"));
}

TEST_F(BadCloud, PlyNegativeOrOversizedCountIsRefusedBeforePclAllocates) {
  // PCL 1.13 reads a negative element count as a huge one and allocates for it (found by
  // tests/fuzz, target ply; the input is tests/fuzz/regressions/ply/negative_vertex_count).
  const std::string tail =
      "property float x\nproperty float y\nproperty float z\nproperty float intensity\n"
      "end_header\n1 2 3 4\n";
  WriteText(dir_ / "negative.ply", "ply\nformat ascii 1.0\nelement vertex -74\n" + tail);
  EXPECT_THAT(ReadError(dir_ / "negative.ply"),
              HasSubstr("negative.ply: PLY element 'vertex' has a count '-74'"));
  WriteText(dir_ / "huge.ply", "ply\nformat ascii 1.0\nelement vertex 1000000000\n" + tail);
  EXPECT_THAT(ReadError(dir_ / "huge.ply"),
              HasSubstr("huge.ply: PLY element 'vertex' has a count '1000000000'"));
}
#endif  // ETDE_IO_HAVE_PLY

#ifdef ETDE_IO_HAVE_PLY
TEST_F(BadCloud, AsciiPlyFromAnotherToolIsReadAndCheckedForLength) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float intensity\nend_header\n";
  WriteText(dir_ / "a.ply", header + "1 2 3 4\nnan nan nan 0\n5 6 7 8\n");
  Frame f;
  ReadCloudFile(dir_ / "a.ply", f);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f.height, 1u);
  EXPECT_EQ(f.points[2].z, 7.0f);
  EXPECT_EQ(f.points[2].intensity, 8.0f);
  EXPECT_FALSE(f.points[1].valid());
  WriteText(dir_ / "short.ply", header + "1 2 3 4\nnan nan nan 0\n");
  EXPECT_THAT(ReadError(dir_ / "short.ply"), HasSubstr("short.ply: "));
}

TEST_F(BadCloud, TruncatedAndGarbagePly) {
  const fs::path file = Good(CloudFormat::kPly, "cut.ply");
  const auto size = fs::file_size(file);
  Truncate(file, size / 2);
  EXPECT_THAT(ReadError(file), HasSubstr("cut.ply: binary PLY data is"));
  Truncate(file, 60);
  EXPECT_THAT(ReadError(file), HasSubstr("cut.ply: "));
  WriteText(dir_ / "g.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n");
  EXPECT_THAT(ReadError(dir_ / "g.ply"), HasSubstr("g.ply: PLY header has no end_header"));
}
#else
TEST_F(BadCloud, PlyIsRefusedWithAClearError) {
  EXPECT_THAT(
      IoErrorOf([&] { WriteCloudFile(dir_ / "a.ply", MakeFrame(4, 3, 0), CloudFormat::kPly); }),
      HasSubstr("a.ply: PLY is not supported in this build"));
  WriteText(dir_ / "b.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
            "property float y\nproperty float z\nproperty float intensity\n"
            "end_header\n1 2 3 4\n");
  EXPECT_THAT(ReadError(dir_ / "b.ply"), HasSubstr("b.ply: PLY is not supported in this build"));
}
#endif  // ETDE_IO_HAVE_PLY

// --------------------------------------------------------------------------------------------
// Bad frames.csv

class BadCsv : public TempDir {
 protected:
  void SetUp() override {
    TempDir::SetUp();
    WriteCloudFile(dir_ / "a.pcd", MakeFrame(4, 3, 0), CloudFormat::kPcdBinary);
  }
  std::string OpenError(const std::string& csv) {
    WriteText(dir_ / "frames.csv", csv);
    return IoErrorOf([&] { RecordingReader reader(dir_); });
  }
  std::string csv() const { return (dir_ / "frames.csv").string(); }
};

TEST_F(BadCsv, ColumnsByNameExtraIgnoredStampOptional) {
  WriteText(dir_ / "frames.csv",
            "gravity_z,extra,file,odometer_m,index,gravity_y,gravity_x\n"
            "2,whatever,a.pcd,1.5,7,0,0\n\n");
  RecordingReader reader(dir_);
  ASSERT_EQ(reader.size(), 1u);
  EXPECT_EQ(reader.meta(0).index, 7u);
  EXPECT_EQ(reader.meta(0).odometer_m, 1.5);
  EXPECT_EQ(reader.meta(0).gravity, Eigen::Vector3d(0, 0, 1));
  EXPECT_FALSE(reader.meta(0).has_stamp);
  Frame f;
  reader.Read(0, f);
  EXPECT_EQ(f.size(), 12u);
}

TEST_F(BadCsv, MissingFilesAndDirectories) {
  EXPECT_THAT(IoErrorOf([&] { RecordingReader r(dir_ / "nowhere"); }),
              HasSubstr("nowhere: not a recording directory"));
  EXPECT_THAT(IoErrorOf([&] { RecordingReader r(dir_); }), HasSubstr("frames.csv: cannot open"));
  EXPECT_THAT(OpenError(""), HasSubstr(csv() + ": empty file (expected a header row)"));
}

TEST_F(BadCsv, MissingRequiredColumn) {
  EXPECT_THAT(OpenError("index,file,odometer_m,gravity_x,gravity_z\n0,a.pcd,0,0,1\n"),
              HasSubstr(csv() + ":1: header has no column 'gravity_y'"));
}

TEST_F(BadCsv, BadNumbersNameLineAndColumn) {
  const std::string header = "index,file,odometer_m,gravity_x,gravity_y,gravity_z,stamp_ns\n";
  EXPECT_THAT(OpenError(header + "0,a.pcd,0,0,0,1,5\n1,a.pcd,abc,0,0,1,\n"),
              HasSubstr(csv() + ":3: column 'odometer_m': 'abc' is not a finite number"));
  EXPECT_THAT(OpenError(header + "x,a.pcd,0,0,0,1,\n"),
              HasSubstr(csv() + ":2: column 'index': 'x' is not a frame number"));
  EXPECT_THAT(OpenError(header + "0,a.pcd,0,0,0,1,1.5\n"),
              HasSubstr(":2: column 'stamp_ns': '1.5' is not an integer"));
  EXPECT_THAT(OpenError(header + "0,a.pcd,0,0,0\n"), HasSubstr(":2: 5 columns, the header has 7"));
}

TEST_F(BadCsv, BadGravity) {
  const std::string header = "index,file,odometer_m,gravity_x,gravity_y,gravity_z\n";
  EXPECT_THAT(OpenError(header + "0,a.pcd,0,0,0,0\n"),
              HasSubstr(":2: column 'gravity_x': gravity vector is zero"));
  EXPECT_THAT(OpenError(header + "0,a.pcd,0,nan,0,1\n"),
              HasSubstr(":2: column 'gravity_x': 'nan' is not a finite number"));
  WriteText(dir_ / "frames.csv", header + "0,a.pcd,0,0,3,4\n");
  EXPECT_NEAR((RecordingReader(dir_).meta(0).gravity - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 0,
              1e-15);
}

// Rows the fuzzer (tests/fuzz, target frames_csv) found accepted wrongly; the inputs are in
// tests/fuzz/regressions/frames_csv.
TEST_F(BadCsv, GravityNearTheDoubleRangeIsNormalised) {
  // |(1e300, 1e300, 0)| overflowed to inf and the "unit" gravity came out (0, 0, 0).
  WriteText(dir_ / "frames.csv",
            "index,file,odometer_m,gravity_x,gravity_y,gravity_z\n0,a.pcd,0,1e300,1e300,0\n");
  const RecordingReader reader(dir_);
  EXPECT_NEAR((reader.meta(0).gravity - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 0, 1e-15);
  EXPECT_NEAR(reader.gravity_norm(0) / 1e300, std::sqrt(2.0), 1e-12);
}

TEST_F(BadCsv, FileOutsideTheRecordingDirectory) {
  const std::string header = "index,file,odometer_m,gravity_x,gravity_y,gravity_z\n";
  const std::string name = dir_.filename().string();
  for (const std::string& file :
       {"../" + name + "/a.pcd", (dir_ / "a.pcd").string(), std::string("./a.pcd")}) {
    EXPECT_THAT(OpenError(header + "0," + file + ",0,0,0,1\n"),
                HasSubstr(csv() + ":2: column 'file': '" + file +
                          "' is not a file name in the recording directory"));
  }
}

TEST_F(BadCsv, RowNamingAMissingFile) {
  EXPECT_THAT(OpenError("index,file,odometer_m,gravity_x,gravity_y,gravity_z\n0,a.pcd,0,0,0,1\n"
                        "1,b.pcd,0,0,0,1\n"),
              HasSubstr(csv() + ":3: column 'file': 'b.pcd' does not exist"));
}

TEST_F(BadCsv, FileThatVanishesOrBreaksAfterOpeningIsAnError) {
  WriteText(dir_ / "frames.csv",
            "index,file,odometer_m,gravity_x,gravity_y,gravity_z\n0,a.pcd,0,0,0,1\n");
  RecordingReader reader(dir_);
  fs::resize_file(dir_ / "a.pcd", fs::file_size(dir_ / "a.pcd") - 4);
  Frame f;
  EXPECT_THAT(IoErrorOf([&] { reader.Read(0, f); }), HasSubstr("a.pcd: binary point data is"));
  fs::remove(dir_ / "a.pcd");
  EXPECT_THAT(IoErrorOf([&] { reader.Read(0, f); }), HasSubstr("a.pcd: no such file"));
  EXPECT_THAT(IoErrorOf([&] { reader.Read(1, f); }), HasSubstr("frame 1 requested"));
}

}  // namespace
}  // namespace etde::io
