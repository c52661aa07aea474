// Linear-time point sampling for the pose fit (§4.1, Fig. 5): two bands of thickness δ_B along
// X_C at the near and far ends of the pose range, M/2 cells by circumferential angle in each, the
// first valid point per cell, one pass over the cloud that stops once all M cells are filled.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

#include "etde/frame.h"
#include "etde/params.h"

namespace etde {

// Largest M the fixed-size buffers (and the fixed-size solver) hold.
inline constexpr int kMaxPosePoints = 256;

// Pixel stride of the interleaved pass order (see SampleBandPoints).
inline constexpr int kSamplingStride = 8;

struct BandSample {
  Eigen::Vector3f point;   // camera frame, metres
  std::int16_t band = 0;   // 0 = near band, 1 = far band
  std::int16_t cell = 0;   // circumferential cell within the band, 0..cells_per_band-1
  std::int32_t pixel = 0;  // index of the point in Frame::points
};

struct SampleSet {
  std::array<BandSample, kMaxPosePoints> samples;
  int count = 0;           // samples filled, in the order the pass found them
  int cells_per_band = 0;  // M/2
  std::array<int, 2> band_count{0, 0};
  std::array<float, 2> band_lo{0.0f, 0.0f};  // X_C range of each band, [lo, hi)
  std::array<float, 2> band_hi{0.0f, 0.0f};
  std::size_t visited = 0;   // points examined before the pass ended (hint tests included)
  bool complete = false;     // every cell filled, so the pass stopped early
  bool budget_stop = false;  // stopped by the budget rule (see SampleBandPoints)
  bool warm = false;         // hints were tried first (the warm variant of SampleBandPoints)
  int hinted = 0;            // cells the hints filled (the first `hinted` samples)
};

// Budget rule: after the first kBudgetSubgrids sub-grids (1/8 of the frame) the pass also stops
// when each band has at least kBudgetFilledPercent % of its cells. The cells still empty then are
// those the field of view cuts (the near band's top and bottom when the camera is tilted or off
// axis): finding their few pixels would cost most of the frame's memory traffic for a handful of
// points, while 3/4 of the circumference already fixes the circle.
inline constexpr int kBudgetSubgrids = kSamplingStride;
inline constexpr int kBudgetFilledPercent = 75;

// Cell of a point at circumferential angle atan2(z_C, y_C) = `angle` (radians, [-π, π]).
int CircumferentialCell(float angle, int cells_per_band);

// Fills `out` (overwritten) with at most 2·(M/2) points, one per cell, visiting each point of the
// frame at most once and stopping as soon as every cell holds a point (or by the budget rule
// above). Never allocates.
//
// Pass order: a plain row-major scan would fill the cells at the top of the image first and
// would have to reach the bottom rows before the lower cells fill, i.e. nearly the whole frame.
// Instead the organized image is visited as kSamplingStride² = 64 interleaved sub-grids (rows
// r0, r0+8, ..., columns c0, c0+8, ...), the offsets (r0, c0) in a "rook" order (each 8
// consecutive sub-grids use every row offset and every column offset once): every sub-grid is a
// uniform, coarse copy of the whole image, so each one already reaches all circumferential
// angles of both bands, and after 8 sub-grids every image row and column has been touched, so
// even a cell with only a thin arc of pixels in its band (where the field of view cuts the near
// band) is reached early. Together the sub-grids visit every pixel exactly once.
// An unorganized cloud (height 1) is visited the same way along its single row.
// Cells are by angle about the camera's X axis (the pipe axis is not known yet; with the camera
// near the axis this is within a few degrees of the angle about the pipe axis).
void SampleBandPoints(const Frame& frame, const PoseParams& pose, const BandParams& bands,
                      SampleSet& out);

struct EllipticCylinder;  // elliptic_cylinder.h

// Warm start of the sampling: per cell, the pixel that filled it in the previous frame, kept
// only after a trusted fit and only for the same bands, cell count and frame geometry.
struct SamplingHints {
  std::array<std::int32_t, kMaxPosePoints> pixel{};  // per slot band·(M/2) + cell; -1: none
  int cells_per_band = 0;
  std::array<float, 2> band_lo{0.0f, 0.0f};
  std::array<float, 2> band_hi{0.0f, 0.0f};
  std::uint32_t width = 0;   // frame geometry the pixels index
  std::uint32_t height = 0;  // (1 for an unorganized cloud)
  bool valid = false;

  void Clear() { valid = false; }
  // Whether the hints were recorded for these bands (SampleSet::band_lo/hi, cells) and a frame
  // of this geometry.
  bool AppliesTo(const Frame& frame, const PoseParams& pose, const BandParams& bands) const;
};

// Records the pixel of every sample of `samples` (taken from `frame`) as its cell's hint.
void RecordHints(const SampleSet& samples, const Frame& frame, SamplingHints& hints);

// The warm variant. Each hinted cell is tried first at its hinted pixel, and the pixel is taken
// when the ray through it meets `previous` (the last trusted pipe model, camera to pipe) inside
// the cell's band and the ray's angle is in the cell. The test uses only the pixel's ray
// direction (a ToF range error lies along the ray, so the direction is exact) and the previous
// model, never the measured range: which pixels are selected does not depend on this frame's
// range noise. (Selecting by the measured X_C does: near the far band, where σ approaches δ_B,
// the points whose noise kept them inside the band are not a fair sample of the wall, and the
// fitted diameter shifts by a few tenths of a millimetre at 8× the default noise.) A hinted
// pixel whose ray has moved out of the band (the camera tilted or moved) is followed along the
// image gradient of that X_C, a Newton step or three, using the rays of its neighbours; a
// dropout at the hint is replaced by a neighbour, and when neither lands in the cell the pixels
// of the square rings around the last position (radius up to 4) are tried with the same test.
// Only if the hints then leave a band below the budget rule (a large move, or a frame unlike the
// last) does the cold pass above (measured X_C, the paper's test) look for the cells still empty;
// otherwise those stay empty (cut by the view, like the cells that had no hint).
// Never allocates; deterministic.
void SampleBandPoints(const Frame& frame, const PoseParams& pose, const BandParams& bands,
                      const SamplingHints& hints, const EllipticCylinder& previous, SampleSet& out);

}  // namespace etde
