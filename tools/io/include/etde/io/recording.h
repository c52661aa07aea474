// A recording directory (docs/conventions.md, "Recording format"): one cloud file per frame,
// frame_%06d.pcd or .ply, and frames.csv with one row per frame:
//   index,file,odometer_m,gravity_x,gravity_y,gravity_z,stamp_ns
// Points and gravity are stored in the camera frame or the optical frame (`frame`); inside the
// project everything is in the camera frame, so the writer and reader convert.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "etde/frame.h"
#include "etde/io/cloud_file.h"

namespace etde::io {

// The frame a recording's points and gravity are stored in (docs/conventions.md).
enum class PointFrame { kCamera, kOptical };

// "camera" or "optical"; anything else throws ConfigError.
PointFrame ParsePointFrame(std::string_view s);
std::string_view PointFrameName(PointFrame frame);

// Writes frames into `dir` (created if needed). Each Write stores the cloud file (written to a
// temporary name, then renamed, so a crash never leaves a truncated frame behind) and then
// appends and flushes its row to frames.csv.partial; Close() renames that to frames.csv. A
// recording is complete exactly when frames.csv exists: one whose writer crashed, was killed or
// was destroyed without Close() has frames.csv.partial only, and RecordingReader refuses it.
// Files are named by frame.meta.index, which must increase from one Write to the next.
class RecordingWriter {
 public:
  explicit RecordingWriter(std::filesystem::path dir, CloudFormat format = CloudFormat::kPcdBinary,
                           PointFrame frame = PointFrame::kCamera);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // `frame` is in the camera frame. Throws IoError.
  void Write(const Frame& frame);
  // After the last frame: closes frames.csv.partial and renames it to frames.csv, marking the
  // recording complete (throws IoError if that fails). The destructor only closes the file: a
  // writer unwound by an exception leaves an incomplete recording.
  void Close();

  std::size_t frames_written() const { return frames_written_; }

 private:
  std::filesystem::path dir_;
  CloudFormat format_;
  PointFrame frame_;
  std::ofstream csv_;
  std::size_t frames_written_ = 0;
  std::uint64_t last_index_ = 0;
  Frame converted_;  // reused buffer for the optical-frame copy
};

// Reads a recording directory one frame at a time. frames.csv is read and checked in the
// constructor (header row, columns found by name, numbers, gravity, that each file exists; an
// incomplete recording, frames.csv.partial without frames.csv, is refused saying so); the cloud
// files are read on demand by Read().
class RecordingReader {
 public:
  // Throws IoError naming frames.csv, the line and the column of the first problem.
  explicit RecordingReader(std::filesystem::path dir, PointFrame frame = PointFrame::kCamera);

  std::size_t size() const { return meta_.size(); }
  // Metadata of frame i (gravity normalised, in the camera frame).
  const FrameMeta& meta(std::size_t i) const { return meta_.at(i); }
  // Length of frame i's gravity vector as frames.csv gives it, before normalisation (a sanity
  // figure: a recorder should write unit vectors).
  double gravity_norm(std::size_t i) const { return gravity_norms_.at(i); }
  // Full path of frame i's cloud file.
  std::string file(std::size_t i) const { return (dir_ / files_.at(i)).string(); }
  const std::filesystem::path& dir() const { return dir_; }

  // Reads frame i into `out` in the camera frame, reusing out.points' capacity. Throws IoError.
  void Read(std::size_t i, Frame& out);

 private:
  std::filesystem::path dir_;
  PointFrame frame_;
  std::vector<FrameMeta> meta_;
  std::vector<std::string> files_;
  std::vector<double> gravity_norms_;
};

}  // namespace etde::io
