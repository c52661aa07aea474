// Point skipping N_p (§5): "uniform point skipping where only one out of every N_p points is
// selected". The one definition of WHICH points: every part that skips points (the SCS transform,
// the partition's capacities, the tests' independent work items, the PCL baseline) uses this.
//
// On an organized frame the pattern is a 2-D lattice: every a-th row × every b-th column with
// a·b = N_p, a ≥ b as balanced as possible (N_p = 8: rows 0, 4, 8, ... × columns 0, 2, 4, ...).
// It is as uniform as a stride of N_p along the row-major buffer (one point in N_p, on a regular
// grid), but reads far less memory: a 1-D stride of 8 points (128 bytes) touches every other
// 64-byte cache line of the whole frame, the lattice only a quarter of the rows (a quarter of the
// lines), so the SCS transform of a frame that is not in cache is several times faster
// (docs/results.md, "Defaults chosen from measurements").
// An unorganized cloud (height 1) keeps the linear stride: every N_p-th point.
#pragma once

#include <cstddef>
#include <cstdint>

#include "etde/frame.h"

namespace etde {

struct PointSkipPattern {
  std::uint32_t width = 0;       // points per row the pattern runs over
  std::uint32_t height = 0;      // rows (1 for an unorganized cloud)
  std::uint32_t row_stride = 1;  // a: every a-th row, starting at row 0
  std::uint32_t col_stride = 1;  // b: every b-th column of those rows, starting at column 0

  std::size_t rows() const { return (height + row_stride - 1) / row_stride; }
  std::size_t cols() const { return (width + col_stride - 1) / col_stride; }
  // Points the pattern selects: at most one in N_p, rounded up at the image's edges.
  std::size_t count() const { return rows() * cols(); }
};

// The lattice for N_p = `point_skip` (values below 1 count as 1) on a width × height organized
// image, or the linear stride when height ≤ 1 (then `width` is the number of points).
constexpr PointSkipPattern MakePointSkipPattern(int point_skip, std::uint32_t width,
                                                std::uint32_t height) {
  const std::uint32_t n = point_skip > 1 ? static_cast<std::uint32_t>(point_skip) : 1u;
  PointSkipPattern p;
  if (height <= 1) {
    p.width = width;
    p.height = width > 0 ? 1u : 0u;
    p.col_stride = n;
    return p;
  }
  // b = the largest divisor of N_p with b² ≤ N_p, a = N_p / b ≥ b.
  std::uint32_t b = 1;
  for (std::uint32_t d = 1; d * d <= n; ++d)
    if (n % d == 0) b = d;
  p.width = width;
  p.height = height;
  p.row_stride = n / b;
  p.col_stride = b;
  return p;
}

// The pattern on `frame`: the lattice when organized (and complete), else the linear stride over
// its points.
inline PointSkipPattern MakePointSkipPattern(int point_skip, const Frame& frame) {
  if (frame.organized() && frame.size() >= static_cast<std::size_t>(frame.width) * frame.height)
    return MakePointSkipPattern(point_skip, frame.width, frame.height);
  return MakePointSkipPattern(point_skip, static_cast<std::uint32_t>(frame.size()), 1);
}

// Calls f(point) for every selected point of `frame`, rows top to bottom, columns left to right
// (the order of the row-major buffer).
template <typename F>
void ForEachSkippedPoint(const Frame& frame, int point_skip, F&& f) {
  const PointSkipPattern p = MakePointSkipPattern(point_skip, frame);
  const PointXYZI* points = frame.points.data();
  for (std::uint32_t row = 0; row < p.height; row += p.row_stride) {
    const PointXYZI* line = points + static_cast<std::size_t>(row) * p.width;
    for (std::uint32_t col = 0; col < p.width; col += p.col_stride) f(line[col]);
  }
}

}  // namespace etde
