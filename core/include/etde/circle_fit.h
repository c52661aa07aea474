// Algebraic (Kåsa) least-squares circle through 2-D points: minimises Σ(x² + y² + Dx + Ey + F)²,
// a 3×3 linear solve (no iteration, no allocation). Exact for points on a circle; used for the
// elbow's extrados centroid curve near the tangent point (§4.3.2).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>

#include "etde/circumcircle.h"

namespace etde {

// nullopt with fewer than 3 points or (nearly) collinear points.
std::optional<Circle2d> FitCircleKasa(std::span<const Eigen::Vector2d> points);

}  // namespace etde
