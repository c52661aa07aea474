// Exact ray–surface intersections of the pipe's pieces, each in its own local frame. Rays start
// inside the pipe and look for the wall where they leave it. Inline: this is the renderer's
// inner loop (one call per pixel and piece the ray passes through).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace etde::sim {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Straight elliptic cylinder along local X: semi-axis a along (0, cos ψ, sin ψ), b across it.
struct EllipticSection {
  double a = 0.0;
  double b = 0.0;
  double cos_psi = 1.0;
  double sin_psi = 0.0;

  // Coordinates of a Y-Z point along the a and b axes.
  double U(double y, double z) const { return cos_psi * y + sin_psi * z; }
  double W(double y, double z) const { return -sin_psi * y + cos_psi * z; }
  // u²/a² + w²/b² − 1: < 0 inside, > 0 outside.
  double Implicit(double y, double z) const {
    const double u = U(y, z) / a;
    const double w = W(y, z) / b;
    return u * u + w * w - 1.0;
  }
  // Outward (unnormalized) normal of the wall at a Y-Z point, in Y-Z.
  Eigen::Vector2d Gradient(double y, double z) const {
    const double gu = U(y, z) / (a * a);
    const double gw = W(y, z) / (b * b);
    return {cos_psi * gu - sin_psi * gw, sin_psi * gu + cos_psi * gw};
  }
};

// The larger root of the ray o + t·d against the infinite elliptic cylinder: where a ray from
// inside leaves it. kNoHit when the ray runs parallel to the axis.
inline double ExitEllipticCylinder(const EllipticSection& e, const Eigen::Vector3d& o,
                                   const Eigen::Vector3d& d) {
  const double ou = e.U(o.y(), o.z()) / e.a;
  const double ow = e.W(o.y(), o.z()) / e.b;
  const double du = e.U(d.y(), d.z()) / e.a;
  const double dw = e.W(d.y(), d.z()) / e.b;
  const double qa = du * du + dw * dw;
  if (qa < 1e-18) return kNoHit;
  const double qb = ou * du + ow * dw;  // half of the linear coefficient
  const double qc = ou * ou + ow * ow - 1.0;
  const double disc = qb * qb - qa * qc;
  if (disc < 0.0) return kNoHit;
  // Numerically stable larger root.
  const double sq = std::sqrt(disc);
  return qb <= 0.0 ? (-qb + sq) / qa : -qc / (qb + sq);
}

// Both roots t1 ≤ t2 of the ray against a circular cylinder of radius r around the axis through
// `p0` with unit direction `axis`. False when the ray misses or runs parallel.
inline bool IntersectCircularCylinder(const Eigen::Vector3d& p0, const Eigen::Vector3d& axis,
                                      double r, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double& t1, double& t2) {
  const Eigen::Vector3d w = o - p0;
  const Eigen::Vector3d wp = w - w.dot(axis) * axis;
  const Eigen::Vector3d dp = d - d.dot(axis) * axis;
  const double qa = dp.squaredNorm();
  if (qa < 1e-18) return false;
  const double qb = wp.dot(dp);
  const double qc = wp.squaredNorm() - r * r;
  const double disc = qb * qb - qa * qc;
  if (disc < 0.0) return false;
  const double sq = std::sqrt(disc);
  const double q = qb <= 0.0 ? -qb + sq : -qb - sq;
  const double ra = q / qa;
  const double rb = (q != 0.0) ? qc / q : ra;
  t1 = std::min(ra, rb);
  t2 = std::max(ra, rb);
  return true;
}

// Torus about local Z through the origin: tube centre circle of radius R in the X-Y plane, tube
// radius r. (|p|² + R² − r²)² − 4R²(x² + y²): < 0 inside the tube.
inline double TorusImplicit(double R, double r, const Eigen::Vector3d& p) {
  const double k = p.squaredNorm() + R * R - r * r;
  return k * k - 4.0 * R * R * (p.x() * p.x() + p.y() * p.y());
}

// Signed distance from the tube surface, metres (> 0 outside): the closed-form check tests use.
inline double TorusSurfaceDistance(double R, double r, const Eigen::Vector3d& p) {
  const double rho = std::hypot(p.x(), p.y());
  return std::hypot(rho - R, p.z()) - r;
}

namespace detail {

// Real roots of t³ + a t² + b t + c = 0 (1 or 3), written to `roots`; returns their count.
inline int SolveCubic(double a, double b, double c, double roots[3]) {
  const double a3 = a / 3.0;
  const double p = b - a * a3;
  const double q = 2.0 * a3 * a3 * a3 - a3 * b + c;
  const double half_q = 0.5 * q;
  const double third_p = p / 3.0;
  const double disc = half_q * half_q + third_p * third_p * third_p;
  if (disc > 0.0) {
    const double sq = std::sqrt(disc);
    roots[0] = std::cbrt(-half_q + sq) + std::cbrt(-half_q - sq) - a3;
    return 1;
  }
  if (third_p >= 0.0) {  // p = q = 0: a triple root
    roots[0] = -a3;
    return 1;
  }
  const double m = 2.0 * std::sqrt(-third_p);
  double arg = 3.0 * q / (p * m);  // (3q / 2p)·sqrt(−3/p), as sqrt(−3/p) = 2/m
  arg = std::clamp(arg, -1.0, 1.0);
  const double phi = std::acos(arg) / 3.0;
  constexpr double kTwoThirdsPi = 2.0943951023931954923;
  roots[0] = m * std::cos(phi) - a3;
  roots[1] = m * std::cos(phi - kTwoThirdsPi) - a3;
  roots[2] = m * std::cos(phi + kTwoThirdsPi) - a3;
  return 3;
}

}  // namespace detail

// First t in (0, t_max] where the ray o + t·d (|d| = 1), starting inside the tube, meets the
// torus. The quartic f(t) = TorusImplicit(o + t·d) is split at the roots of its derivative (a
// cubic, closed form) into monotone pieces; the first piece whose sign changes brackets the
// root, which safeguarded Newton iteration on the distance to the tube surface (nearly linear
// along the ray, unlike the quartic) polishes to 1e-7 m. kNoHit when the ray leaves
// (0, t_max] inside the tube.
inline double ExitTorus(double R, double r, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                        double t_max) {
  // f(t) = (t² + 2 g t + h)² − 4R²(α t² + 2 β t + γ) with |d| = 1.
  const double g = o.dot(d);
  const double h = o.squaredNorm() + R * R - r * r;
  const double four_r2 = 4.0 * R * R;
  const double alpha = d.x() * d.x() + d.y() * d.y();
  const double beta = o.x() * d.x() + o.y() * d.y();
  const double gamma = o.x() * o.x() + o.y() * o.y();
  const double c3 = 4.0 * g;
  const double c2 = 4.0 * g * g + 2.0 * h - four_r2 * alpha;
  const double c1 = 4.0 * g * h - 2.0 * four_r2 * beta;
  const double c0 = h * h - four_r2 * gamma;
  const auto f = [&](double t) { return (((t + c3) * t + c2) * t + c1) * t + c0; };

  if (c0 >= 0.0) return 0.0;  // the origin is on or outside the wall already
  // A straight chord inside the tube is at most 4·sqrt(R r) long (r < R).
  t_max = std::min(t_max, 4.0 * std::sqrt(R * r) + 1e-6);

  double bounds[4];
  int n = 0;
  // Where ρ ≥ R along the whole ray piece, q = (ρ − R)² + z² is convex in t (ρ is convex,
  // (x − R)² is convex and increasing for x ≥ R), so the inside is one interval and the exit
  // is bracketed by [0, t_max] alone. Otherwise (the ray passes over the bend's inside, where
  // it may leave and re-enter the tube) split at the quartic's critical points.
  const double t_rho_min = alpha > 0.0 ? std::clamp(-beta / alpha, 0.0, t_max) : 0.0;
  const double rho2_min = (alpha * t_rho_min + 2.0 * beta) * t_rho_min + gamma;
  if (rho2_min < R * R) {
    double crit[3];
    const int n_crit = detail::SolveCubic(0.75 * c3, 0.5 * c2, 0.25 * c1, crit);
    for (int i = 0; i < n_crit; ++i) {
      if (crit[i] > 0.0 && crit[i] < t_max) bounds[n++] = crit[i];
    }
  }
  for (int i = 1; i < n; ++i) {  // insertion sort of at most three values
    for (int k = i; k > 0 && bounds[k - 1] > bounds[k]; --k) std::swap(bounds[k - 1], bounds[k]);
  }
  bounds[n++] = t_max;

  double lo = 0.0;
  for (int i = 0; i < n; ++i) {
    const double hi = bounds[i];
    if (f(hi) < 0.0) {
      lo = hi;
      continue;
    }
    // The root is in [lo, hi]. The distance to the tube surface s(t) = |(ρ − R, z)| − r has
    // the sign of f (f = s·(s + 2r)·((ρ + R)² + z² − r²), the last factor > 0) and is nearly
    // linear along the ray, so Newton on s converges in a few steps, each kept inside the
    // bracket; the first step is the sphere-tracing step −s (s is 1-Lipschitz).
    double a = lo;
    double b = hi;
    double t = lo;
    for (int it = 0; it < 40; ++it) {
      const Eigen::Vector3d p = o + t * d;
      const double rho = std::max(std::sqrt(p.x() * p.x() + p.y() * p.y()), 1e-300);
      const double dr = rho - R;
      const double dist = std::max(std::sqrt(dr * dr + p.z() * p.z()), 1e-300);
      const double s = dist - r;
      if (std::abs(s) < 1e-7) return t;  // 0.1 µm: far below any depth noise
      if (s < 0.0) {
        a = t;
      } else {
        b = t;
      }
      double next = t - s;  // first step: sphere tracing, never passes the wall
      if (it > 0) {
        // s' = (dr·(p_xy·d_xy)/ρ + z·d_z)/dist; the step s/s' written with one division.
        const double slope = dr * (p.x() * d.x() + p.y() * d.y()) + p.z() * d.z() * rho;
        next = t - s * dist * rho / slope;
      }
      if (!(next > a && next < b)) next = 0.5 * (a + b);
      t = next;
    }
    return t;
  }
  return kNoHit;
}

}  // namespace etde::sim
