// The elliptic-cylinder residuals as templates (private to etde_core): evaluated in double by
// the model (elliptic_cylinder.cc) and the fitter's analytic cost, and in ceres::Jet by the
// automatic-differentiation reference of the fitter's Jacobian (cylinder_fitter.cc).
#pragma once

#include <cmath>
#include <limits>

#include "etde/params.h"

namespace etde::cylinder_residual {

// The cross-section's conic r0⁻²·[[1+k1, k2], [k2, 1−k1]] in the entries the residuals use.
template <typename T>
struct Conic {
  T yy, yz, zz;
};

template <typename T>
Conic<T> ConicFromParameters(const T& r0, const T& k1, const T& k2) {
  const T q0 = T(1.0) / (r0 * r0);
  return {q0 * (T(1.0) + k1), q0 * k2, q0 * (T(1.0) - k1)};
}

// Range t > 0 at which the ray from the lens (pipe-frame offset o) along pipe-frame direction w
// meets the wall: (o + t·w)^T·Q·(o + t·w) = 1, i.e. A t² + 2 B t + C = 0 with C = o^T Q o − 1 < 0
// inside the pipe, so the positive root always exists. Written to avoid cancellation.
template <typename T>
T RayWallRange(const Conic<T>& q, const T& oy, const T& oz, const T& c, const T& wy, const T& wz) {
  const T a = q.yy * wy * wy + T(2.0) * q.yz * wy * wz + q.zz * wz * wz;
  const T b = (q.yy * oy + q.yz * oz) * wy + (q.yz * oy + q.zz * oz) * wz;
  const T disc = b * b - a * c;
  if (!(disc > T(0.0)) || !(a > T(0.0))) return T(std::numeric_limits<double>::quiet_NaN());
  using std::sqrt;
  const T s = sqrt(disc);
  return b <= T(0.0) ? (s - b) / a : -c / (b + s);
}

// One point's residual. `r1`, `r2`: rows Y and Z of the camera-to-pipe rotation.
template <typename T>
T Residual(PoseResidual kind, const T* r1, const T* r2, const T& oy, const T& oz, const Conic<T>& q,
           const T& c, const T& r0, double ux, double uy, double uz, double range) {
  const T wy = r1[0] * ux + r1[1] * uy + r1[2] * uz;
  const T wz = r2[0] * ux + r2[1] * uy + r2[2] * uz;
  if (kind == PoseResidual::kAlongRay) {
    // RU-EPD: the range error along the sensing ray, linear in the measured range.
    const T t = RayWallRange(q, oy, oz, c, wy, wz);
    // A ray that misses the model (lens outside it) gets the full range as its error.
    if (!(t == t)) return T(range);
    return T(range) - t;
  }
  // Canonical ellipse equation y²/a² + z²/b² − 1 (rotated), scaled by r0/2 to about metres.
  const T qy = wy * range + oy;
  const T qz = wz * range + oz;
  return (q.yy * qy * qy + T(2.0) * q.yz * qy * qz + q.zz * qz * qz - T(1.0)) * r0 * T(0.5);
}

}  // namespace etde::cylinder_residual
