#include "etde/band_sampling.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace etde {

namespace {

struct Phase {
  int row = 0;
  int col = 0;
};

// The kSamplingStride² sub-grid offsets in "rook" order: sub-grid k has row offset
// br(k mod 8) and column offset (3·row + br(k div 8)) mod 8, br = bit reversal of 3 bits. Each run
// of 8 consecutive sub-grids uses every row offset and every column offset once (a spread
// lattice), so after 8 sub-grids every row and column of the image has been touched: a thin
// arc of a band that is only a pixel or two high (where the field of view cuts the near band)
// or a small patch of a few pixels is reached within the first ~8–16 sub-grids, not at the end.
constexpr std::array<Phase, kSamplingStride * kSamplingStride> RookOrder() {
  constexpr std::array<int, 8> kBitReversed{0, 4, 2, 6, 1, 5, 3, 7};
  std::array<Phase, kSamplingStride * kSamplingStride> order{};
  for (int k = 0; k < kSamplingStride * kSamplingStride; ++k) {
    const int row = kBitReversed[k % 8];
    order[k] = {row, (3 * row + kBitReversed[k / 8]) % 8};
  }
  return order;
}
constexpr auto kPhaseOrder = RookOrder();
static_assert(kSamplingStride == 8, "RookOrder is written for 3 bits");

}  // namespace

int CircumferentialCell(float angle, int cells_per_band) {
  constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;
  const float unit = (angle + std::numbers::pi_v<float>) / kTwoPi;  // [0, 1]
  const int cell = static_cast<int>(unit * static_cast<float>(cells_per_band));
  return std::clamp(cell, 0, cells_per_band - 1);
}

void SampleBandPoints(const Frame& frame, const PoseParams& pose, const BandParams& bands,
                      SampleSet& out) {
  const int cells = std::clamp(pose.num_points, 2, kMaxPosePoints) / 2;
  const int total_cells = 2 * cells;
  out.count = 0;
  out.cells_per_band = cells;
  out.band_count = {0, 0};
  out.visited = 0;
  out.complete = false;
  out.budget_stop = false;
  // §4.1: the two bands at the ends of the pose range, as far apart as possible.
  const float thickness = static_cast<float>(pose.band_thickness_m);
  out.band_lo = {static_cast<float>(bands.pose_near_m),
                 static_cast<float>(bands.pose_far_m) - thickness};
  out.band_hi = {static_cast<float>(bands.pose_near_m) + thickness,
                 static_cast<float>(bands.pose_far_m)};

  std::array<bool, kMaxPosePoints> filled{};
  const std::uint32_t width =
      frame.organized() ? frame.width : static_cast<std::uint32_t>(frame.size());
  const std::uint32_t height = frame.organized() ? frame.height : (frame.size() > 0 ? 1u : 0u);
  if (width == 0 || height == 0 || frame.size() < static_cast<std::size_t>(width) * height) return;
  const PointXYZI* points = frame.points.data();

  std::size_t visited = 0;
  const int budget_cells = (cells * kBudgetFilledPercent + 99) / 100;
  for (int subgrid = 0; subgrid < kSamplingStride * kSamplingStride; ++subgrid) {
    const Phase& phase = kPhaseOrder[subgrid];
    if (subgrid == kBudgetSubgrids && out.band_count[0] >= budget_cells &&
        out.band_count[1] >= budget_cells) {
      out.visited = visited;
      out.budget_stop = true;
      return;
    }
    for (std::uint32_t row = phase.row; row < height; row += kSamplingStride) {
      const PointXYZI* line = points + static_cast<std::size_t>(row) * width;
      for (std::uint32_t col = phase.col; col < width; col += kSamplingStride) {
        ++visited;
        const PointXYZI& p = line[col];
        // NaN (invalid) compares false, so invalid points never enter a band.
        int band;
        if (p.x >= out.band_lo[0] && p.x < out.band_hi[0]) {
          band = 0;
        } else if (p.x >= out.band_lo[1] && p.x < out.band_hi[1]) {
          band = 1;
        } else {
          continue;
        }
        if (!std::isfinite(p.y) || !std::isfinite(p.z)) continue;
        const int cell = CircumferentialCell(std::atan2(p.z, p.y), cells);
        const int slot = band * cells + cell;
        if (filled[slot]) continue;
        filled[slot] = true;
        BandSample& s = out.samples[out.count++];
        s.point = {p.x, p.y, p.z};
        s.band = static_cast<std::int16_t>(band);
        s.cell = static_cast<std::int16_t>(cell);
        ++out.band_count[band];
        if (out.count == total_cells) {  // §4.1: stop as soon as M points are found
          out.visited = visited;
          out.complete = true;
          return;
        }
      }
    }
  }
  out.visited = visited;
}

}  // namespace etde
