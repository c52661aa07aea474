// Helpers shared by the simulator's tests: small cameras and physics switched off, so each test
// checks one effect against its own independent expectation.
#pragma once

#include <Eigen/Geometry>

#include "etde/params.h"
#include "etde/sim/scenario.h"

namespace etde::sim::testing {

inline CameraParams SmallCamera(int width = 160, int height = 120) {
  CameraParams c;
  c.width = width;
  c.height = height;
  return c;
}

// Exact geometry: no noise, no invalid returns, no mixing, no dropouts.
inline void PhysicsOff(Scenario& s) {
  PhysicsSpec& p = s.physics;
  p.intensity_noise = false;
  p.depth_noise = false;
  p.invalid_returns = false;
  p.flying_pixels = false;
  p.multipath = false;
  p.dropouts = false;
  p.rope = false;
}

inline void NoWobble(Scenario& s) {
  TrajectorySpec& t = s.trajectory;
  t.pitch_amplitude = t.yaw_amplitude = 0.0;
  t.dy_amplitude_m = t.dz_amplitude_m = 0.0;
  t.dy_offset_m = t.dz_offset_m = 0.0;
  s.imu.gravity_noise = 0.0;
  s.odometer.noise_m = 0.0;
}

inline Scenario Prototype() {
  Scenario s;
  s.segments = {Segment::Straight(6.0), Segment::Elbow(0.762, DegToRad(90), 0.0),
                Segment::Straight(6.0), Segment::Tee(0.2421, 0.0), Segment::Straight(6.0)};
  return s;
}

// Larger root of |o⊥ + t d⊥|² = r² for a circular pipe along world X (independent closed form).
inline double CircleExit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r) {
  const double a = d.y() * d.y() + d.z() * d.z();
  const double b = 2.0 * (o.y() * d.y() + o.z() * d.z());
  const double c = o.y() * o.y() + o.z() * o.z() - r * r;
  return (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
}

}  // namespace etde::sim::testing
