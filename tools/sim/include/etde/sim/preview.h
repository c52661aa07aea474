// A quick look at one frame: a PNG with the range image, the intensity image and a top view of
// the points (camera X up the panel, Y to the right), side by side.
#pragma once

#include <filesystem>
#include <string>

#include "etde/frame.h"

namespace etde::sim {

struct PreviewOptions {
  double max_range_m = 4.0;    // range colour scale 0..max
  double top_forward_m = 3.5;  // top view: camera X from 0 to this
  double top_half_width_m = 0.8;
  int panel_scale = 2;  // each panel is the frame downsampled by this (1 = full size)
  std::string caption;  // drawn nowhere; kept in the PNG's tEXt "Title" chunk
};

// Writes the preview of `frame` (camera frame) to `file`. Throws etde::io::IoError.
void WritePreviewPng(const Frame& frame, const std::filesystem::path& file,
                     const PreviewOptions& options = {});

}  // namespace etde::sim
