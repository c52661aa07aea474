// A closed-form ray cast of a straight elliptic pipe for a known camera pose: the independent
// expectation of the pose tests (no dependency on the simulator). Range noise is Gaussian along
// each ray, σ(ρ) = sigma0 + sigma2·ρ² (ToF noise grows as the return weakens, ∝ range², see
// docs/glossary.md), plus optional flying pixels and dropouts.
#pragma once

#include <cstdint>

#include "etde/frame.h"
#include "etde/params.h"
#include "etde/pipe_pose.h"

namespace etde::test {

struct RaycastNoise {
  double sigma0_m = 0.0;          // range noise at zero range
  double sigma2_m = 0.0;          // growth per (range / 1 m)²
  double flying_fraction = 0.0;   // points moved along their ray to ρ·U(0.5, 0.95) ("flying")
  double dropout_fraction = 0.0;  // points made invalid (NaN)
  // The defaults the pose evaluation uses: 1 mm + 3 mm·ρ² (≈ 2 mm at 0.55 m, 5.3 mm at 1.2 m),
  // 0.5 % flying pixels, 2 % dropouts.
  static RaycastNoise Default() { return {0.001, 0.003, 0.005, 0.02}; }
};

// Renders an organized camera-frame frame (docs/conventions.md) of the straight pipe with section
// (pose.d_max, pose.d_min, pose.ovality_angle), the camera at `pose`. Pinhole rays through the
// pixel centres of `camera` (width × height, hfov × vfov). Returns beyond camera.max_range_m or
// nearer than camera.min_range_m are invalid. `out` is reused (resized only when needed).
void RenderStraightPipe(const CameraParams& camera, const PipePose& pose, const RaycastNoise& noise,
                        std::uint64_t seed, Frame& out);

// Exact range along the unit camera-frame ray `dir` to the wall of the pipe of `pose`
// (NaN when it does not hit).
double StraightPipeRange(const PipePose& pose, const Eigen::Vector3d& dir);

}  // namespace etde::test
