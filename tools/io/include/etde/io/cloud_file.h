// One point cloud file (PCD ascii / binary / binary_compressed, or binary PLY) with the fields
// x y z intensity as float32, organized (width × height) or not (height 1), NaN for invalid
// points (docs/conventions.md, "Recording format"). The points are written and read as they are: no
// frame conversion happens here (RecordingWriter / RecordingReader do that).
#pragma once

#include <filesystem>
#include <string_view>

#include "etde/frame.h"

namespace etde::io {

enum class CloudFormat { kPcdBinary, kPcdAscii, kPcdBinaryCompressed, kPly };

// "pcd_binary", "pcd_ascii", "pcd_binary_compressed", "ply"; ParseCloudFormat throws ConfigError.
std::string_view CloudFormatName(CloudFormat format);
CloudFormat ParseCloudFormat(std::string_view name);
// File name extension without the dot: "pcd" or "ply".
std::string_view CloudFileExtension(CloudFormat format);

// Writes frame.width × frame.height points (frame.points.size() must equal that). Throws IoError.
void WriteCloudFile(const std::filesystem::path& file, const Frame& frame, CloudFormat format);

// Reads width, height and points into `out` (out.meta is left alone; out.points keeps its
// capacity). The format is detected from the file (.pcd: any PCD encoding, .ply). Throws IoError
// naming the file and the problem when it is missing, truncated, corrupt, lacks one of the
// fields x y z intensity, or holds a number of points other than width × height.
void ReadCloudFile(const std::filesystem::path& file, Frame& out);

}  // namespace etde::io
