#include "etde/io/recording.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <system_error>

#include "etde/io/crash_safe_output.h"
#include "etde/io/errors.h"
#include "number_text.h"

namespace etde::io {

namespace {

namespace fs = std::filesystem;

constexpr const char* kCsvName = "frames.csv";

std::string FrameFileName(std::uint64_t index, CloudFormat format) {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%06llu.", static_cast<unsigned long long>(index));
  return name + std::string(CloudFileExtension(format));
}

std::vector<std::string_view> SplitCsv(std::string_view line) {
  std::vector<std::string_view> cells;
  while (true) {
    const std::size_t comma = line.find(',');
    cells.push_back(detail::TrimSpace(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return cells;
}

}  // namespace

PointFrame ParsePointFrame(std::string_view s) {
  if (s == "camera") return PointFrame::kCamera;
  if (s == "optical") return PointFrame::kOptical;
  throw ConfigError("frame '" + std::string(s) +
                    "' is not one of: camera (X forward, Y right, Z down), optical (x right, y "
                    "down, z forward)");
}

std::string_view PointFrameName(PointFrame frame) {
  return frame == PointFrame::kOptical ? "optical" : "camera";
}

// ---------------------------------------------------------------------------------------------

RecordingWriter::RecordingWriter(fs::path dir, CloudFormat format, PointFrame frame)
    : dir_(std::move(dir)), format_(format), frame_(frame) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw IoError(dir_.string() + ": cannot create the recording directory: " + ec.message());
  // frames.csv is written as frames.csv.partial and renamed by Close(): a recording is complete
  // exactly when frames.csv exists. A stale frames.csv from an earlier recording goes first.
  fs::remove(dir_ / kCsvName, ec);
  const fs::path csv = PartialPath(dir_ / kCsvName);
  csv_.open(csv, std::ios::binary | std::ios::trunc);
  if (!csv_) throw IoError(csv.string() + ": cannot create the file");
  csv_ << "index,file,odometer_m,gravity_x,gravity_y,gravity_z,stamp_ns\n";
  csv_.flush();
  if (!csv_) throw IoError(csv.string() + ": cannot write the header");
}

RecordingWriter::~RecordingWriter() {
  if (csv_.is_open()) csv_.close();  // errors cannot be reported from a destructor
}

void RecordingWriter::Write(const Frame& frame) {
  const fs::path csv = PartialPath(dir_ / kCsvName);
  if (!csv_.is_open()) throw IoError(csv.string() + ": the recording is already closed");
  if (frames_written_ > 0 && frame.meta.index <= last_index_) {
    throw IoError(dir_.string() + ": frame index " + std::to_string(frame.meta.index) +
                  " does not increase (previous " + std::to_string(last_index_) + ")");
  }
  const Frame* stored = &frame;
  Eigen::Vector3d gravity = frame.meta.gravity;
  if (frame_ == PointFrame::kOptical) {
    converted_.width = frame.width;
    converted_.height = frame.height;
    converted_.points.resize(frame.points.size());
    for (std::size_t i = 0; i < frame.points.size(); ++i)
      converted_.points[i] = CameraToOptical(frame.points[i]);
    gravity = CameraToOptical(gravity);
    stored = &converted_;
  }
  const std::string name = FrameFileName(frame.meta.index, format_);
  const fs::path target = dir_ / name;
  WriteCloudFile(PartialPath(target), *stored, format_);
  CommitPartial(target);

  csv_ << frame.meta.index << ',' << name << ',' << detail::FormatNumber(frame.meta.odometer_m)
       << ',' << detail::FormatNumber(gravity.x()) << ',' << detail::FormatNumber(gravity.y())
       << ',' << detail::FormatNumber(gravity.z()) << ',';
  if (frame.meta.has_stamp) csv_ << frame.meta.stamp_ns;
  csv_ << '\n';
  csv_.flush();
  if (!csv_)
    throw IoError(csv.string() + ": cannot append the row of frame " +
                  std::to_string(frame.meta.index));
  last_index_ = frame.meta.index;
  ++frames_written_;
}

void RecordingWriter::Close() {
  if (!csv_.is_open()) return;
  csv_.close();
  if (!csv_) throw IoError(PartialPath(dir_ / kCsvName).string() + ": cannot close the file");
  CommitPartial(dir_ / kCsvName);
}

// ---------------------------------------------------------------------------------------------

RecordingReader::RecordingReader(fs::path dir, PointFrame frame)
    : dir_(std::move(dir)), frame_(frame) {
  const fs::path csv = dir_ / kCsvName;
  std::error_code ec;
  if (!fs::is_directory(dir_, ec))
    throw IoError(dir_.string() + ": not a recording directory (no such directory)");
  if (!fs::exists(csv, ec) && fs::exists(PartialPath(csv), ec)) {
    throw IoError(dir_.string() +
                  ": incomplete recording: frames.csv.partial but no frames.csv (the recorder "
                  "stopped before its last frame and frames.csv were written); record it again");
  }
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw IoError(csv.string() + ": cannot open (a recording directory needs frames.csv)");

  std::string line;
  std::size_t line_number = 0;
  // Header: columns located by name; extra columns are ignored.
  std::map<std::string, std::size_t, std::less<>> column;
  while (std::getline(in, line)) {
    ++line_number;
    if (!detail::TrimSpace(line).empty()) break;
  }
  if (line_number == 0 || detail::TrimSpace(line).empty())
    throw IoError(csv.string() + ": empty file (expected a header row)");
  {
    const std::vector<std::string_view> names = SplitCsv(line);
    for (std::size_t i = 0; i < names.size(); ++i) column.emplace(std::string(names[i]), i);
  }
  const char* required[] = {"index", "file", "odometer_m", "gravity_x", "gravity_y", "gravity_z"};
  for (const char* name : required) {
    if (column.find(name) == column.end()) {
      throw IoError(csv.string() + ":" + std::to_string(line_number) + ": header has no column '" +
                    name + "' (required: index,file,odometer_m,gravity_x,gravity_y,gravity_z)");
    }
  }
  const auto stamp_column = column.find("stamp_ns");
  std::size_t needed = 0;
  for (const auto& [name, i] : column) needed = std::max(needed, i + 1);

  while (std::getline(in, line)) {
    ++line_number;
    if (detail::TrimSpace(line).empty()) continue;
    const std::vector<std::string_view> cells = SplitCsv(line);
    const std::string where = csv.string() + ":" + std::to_string(line_number);
    if (cells.size() < needed) {
      throw IoError(where + ": " + std::to_string(cells.size()) + " columns, the header has " +
                    std::to_string(needed));
    }
    const auto cell = [&](const char* name) { return cells[column.find(name)->second]; };
    const auto bad = [&](const char* name, const std::string& what) -> IoError {
      return IoError(where + ": column '" + name + "': " + what);
    };
    const auto number = [&](const char* name) {
      const std::optional<double> value = detail::ParseNumber<double>(cell(name));
      if (!value || !std::isfinite(*value))
        throw bad(name, "'" + std::string(cell(name)) + "' is not a finite number");
      return *value;
    };
    FrameMeta meta;
    const std::optional<std::uint64_t> index = detail::ParseNumber<std::uint64_t>(cell("index"));
    if (!index) throw bad("index", "'" + std::string(cell("index")) + "' is not a frame number");
    meta.index = *index;
    meta.odometer_m = number("odometer_m");
    Eigen::Vector3d gravity(number("gravity_x"), number("gravity_y"), number("gravity_z"));
    // stableNorm: components near the double range (1e300) must not overflow to inf.
    const double norm = gravity.stableNorm();
    if (!(norm > 1e-9)) throw bad("gravity_x", "gravity vector is zero; it must be a direction");
    gravity /= norm;
    meta.gravity = frame_ == PointFrame::kOptical ? OpticalToCamera(gravity) : gravity;
    if (stamp_column != column.end() && !cells[stamp_column->second].empty()) {
      const std::optional<std::int64_t> stamp =
          detail::ParseNumber<std::int64_t>(cells[stamp_column->second]);
      if (!stamp) {
        throw bad("stamp_ns", "'" + std::string(cells[stamp_column->second]) +
                                  "' is not an integer nanosecond time");
      }
      meta.stamp_ns = *stamp;
      meta.has_stamp = true;
    }
    const std::string file(cell("file"));
    if (file.empty()) throw bad("file", "empty file name");
    // A recording is one directory: a path elsewhere ("../x", "/x", "sub/x") is not its frame.
    if (fs::path(file).filename() != fs::path(file) || file == "." || file == "..")
      throw bad("file", "'" + file + "' is not a file name in the recording directory");
    if (!fs::is_regular_file(dir_ / file, ec))
      throw bad("file", "'" + file + "' does not exist in " + dir_.string());
    meta_.push_back(meta);
    files_.push_back(file);
    gravity_norms_.push_back(norm);
  }
}

void RecordingReader::Read(std::size_t i, Frame& out) {
  if (i >= meta_.size()) {
    throw IoError(dir_.string() + ": frame " + std::to_string(i) +
                  " requested, the recording has " + std::to_string(meta_.size()));
  }
  const fs::path path = dir_ / files_[i];
  ReadCloudFile(path, out);
  if (frame_ == PointFrame::kOptical) {
    for (PointXYZI& p : out.points) p = OpticalToCamera(p);
  }
  out.meta = meta_[i];
}

}  // namespace etde::io
