// The elbow plane (§4.3.1): it contains X_S and makes the angle θ_E with the X_S–Y_S plane.
// In-plane coordinates of an SCS point: x along X_S and u = y cos θ_E + z sin θ_E toward the
// bend (the elbow's Y_E); d = −y sin θ_E + z cos θ_E is the signed distance from the plane.
#pragma once

#include <cmath>

namespace etde {

class ElbowPlane {
 public:
  explicit ElbowPlane(double theta) : cos_(std::cos(theta)), sin_(std::sin(theta)) {}
  double InPlane(double y, double z) const { return y * cos_ + z * sin_; }    // u
  double OffPlane(double y, double z) const { return -y * sin_ + z * cos_; }  // d

 private:
  double cos_, sin_;
};

}  // namespace etde
