#include "etde/pose_fit.h"

#include <ceres/jet.h>
#include <ceres/tiny_solver.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace etde {

namespace {

constexpr int kNumParameters = 7;  // r0, k1, k2, tilt_y, tilt_z, offset_y, offset_z
constexpr int kInitRefits = 2;     // outlier-rejecting refits of each band's circle
// LM stops when a step is shorter than this fraction of |x| (x ≈ (r0, ..., offsets), |x| ≈ r0):
// 1e-6 of a 0.24 m radius is 0.24 µm and 0.24 µrad of tilt, three orders below the accuracy
// targets (1 mm, 0.3°); a tighter stop only buys Jacobian evaluations.
constexpr double kParameterTolerance = 1e-6;
// A seed circle's inlier band in the camera Y-Z plane: wide enough for the radial noise and the
// tilt's (< 1 mm) distortion of a band's cross-section, narrow against flying pixels.
constexpr double kSeedInlierM = 0.01;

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

// The cost for ceres::TinySolver with exactly N residuals and their analytic Jacobian (column-
// major N × 7): points beyond `count` and points of weight 0 give a constant 0 residual (so a
// fixed N never needs a dynamic size). Analytic rather than autodiff: the derivatives below
// take a few dozen flops per point, a Jet<7> evaluation of the same residual several times that,
// and the Jacobian is most of the solve.
//
// Parameters x: r0, k1, k2 (conic q0·[[1+k1, k2], [k2, 1−k1]], q0 = r0⁻²), the tilts x3 about Y
// and x4 about Z (rows Y, Z of Rz(x4)·Ry(x3): m1 = (sin x4 cos x3, cos x4, sin x4 sin x3),
// m2 = (−sin x3, 0, cos x3)), the lens offset (x5, x6). A point's pipe-frame ray direction is
// w = (m1·v, m2·v) with v = start·u.
//  along_ray: r = range − t, t the root of F(t) = form(o + t·w) − 1 = 0; by implicit
//    differentiation ∂t/∂θ = −F_θ / F_t with, at the wall point (P, Q) = o + t·w and
//    g = conic·(P, Q): F_t = 2 g·w (= 2·sqrt(disc) > 0), F_r0 = −2/r0, F_k1 = q0 (P² − Q²),
//    F_k2 = 2 q0 P Q, F_o = 2 g, F_x3,4 = 2 t g·∂w/∂x3,4; so ∂r/∂θ = F_θ / F_t.
//  canonical: e = (form(h) − 1)·r0/2 with h = o + range·w: ∂e/∂r0 = −1 − (form − 1)/2,
//    ∂e/∂k1 = (r0/2) q0 (hy² − hz²), ∂e/∂k2 = r0 q0 hy hz, ∂e/∂o = r0·conic·h,
//    ∂e/∂x3,4 = r0·range·(conic·h)·∂w/∂x3,4.
template <int N>
struct CylinderCost {
  using Scalar = double;
  enum { NUM_RESIDUALS = N, NUM_PARAMETERS = kNumParameters };

  std::array<double, N> ux{}, uy{}, uz{}, range{}, weight{};
  std::array<double, N> vx{}, vy{}, vz{};  // start·u, set by SetStart
  int count = 0;
  Eigen::Matrix3d start = Eigen::Matrix3d::Identity();  // rotation the tilts are applied to
  PoseResidual kind = PoseResidual::kAlongRay;

  void SetStart(const Eigen::Matrix3d& rotation) {
    start = rotation;
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d v = start * Eigen::Vector3d(ux[i], uy[i], uz[i]);
      vx[i] = v.x();
      vy[i] = v.y();
      vz[i] = v.z();
    }
  }

  bool operator()(const double* x, double* residuals, double* jacobian) const {
    const double ca = std::cos(x[3]), sa = std::sin(x[3]), cb = std::cos(x[4]), sb = std::sin(x[4]);
    const double m1[3] = {sb * ca, cb, sb * sa};
    const double m2[3] = {-sa, 0.0, ca};
    const double m1_a[3] = {-sb * sa, 0.0, sb * ca};  // ∂m1/∂x3
    const double m1_b[3] = {cb * ca, -sb, cb * sa};   // ∂m1/∂x4
    const double m2_a[3] = {-ca, 0.0, -sa};           // ∂m2/∂x3 (∂m2/∂x4 = 0)
    const double r0 = x[0];
    const Conic<double> q = ConicFromParameters(x[0], x[1], x[2]);
    const double q0 = 1.0 / (r0 * r0);
    const double oy = x[5], oz = x[6];
    const double c = oy * (q.yy * oy + q.yz * oz) + oz * (q.yz * oy + q.zz * oz) - 1.0;
    const auto set_jacobian = [&](int i, const std::array<double, kNumParameters>& row) {
      if (jacobian == nullptr) return;
      for (int j = 0; j < kNumParameters; ++j) jacobian[i + N * j] = row[j];
    };
    constexpr std::array<double, kNumParameters> kZero{};
    for (int i = 0; i < N; ++i) {
      if (i >= count || weight[i] == 0.0) {
        residuals[i] = 0.0;
        set_jacobian(i, kZero);
        continue;
      }
      const double w = weight[i];
      const double v[3] = {vx[i], vy[i], vz[i]};
      const double wy = m1[0] * v[0] + m1[1] * v[1] + m1[2] * v[2];
      const double wz = m2[0] * v[0] + m2[2] * v[2];
      const double wy_a = m1_a[0] * v[0] + m1_a[2] * v[2];
      const double wy_b = m1_b[0] * v[0] + m1_b[1] * v[1] + m1_b[2] * v[2];
      const double wz_a = m2_a[0] * v[0] + m2_a[2] * v[2];
      if (kind == PoseResidual::kAlongRay) {
        // RU-EPD: the range error along the sensing ray, linear in the measured range.
        const double t = RayWallRange(q, oy, oz, c, wy, wz);
        const double py = oy + t * wy, pz = oz + t * wz;
        const double gy = q.yy * py + q.yz * pz, gz = q.yz * py + q.zz * pz;
        const double f_t = 2.0 * (gy * wy + gz * wz);
        // A ray that misses the model (lens outside it) gets the full range as its error.
        if (!std::isfinite(t) || !(f_t > 0.0)) {
          residuals[i] = w * range[i];
          set_jacobian(i, kZero);
          continue;
        }
        residuals[i] = w * (range[i] - t);
        const double k = w / f_t;  // ∂r/∂θ = w·F_θ / F_t
        set_jacobian(i, {k * (-2.0 / r0), k * q0 * (py * py - pz * pz), k * 2.0 * q0 * py * pz,
                         k * 2.0 * t * (gy * wy_a + gz * wz_a), k * 2.0 * t * gy * wy_b,
                         k * 2.0 * gy, k * 2.0 * gz});
        continue;
      }
      // Canonical ellipse equation y²/a² + z²/b² − 1 (rotated), scaled by r0/2 to about metres.
      const double hy = wy * range[i] + oy, hz = wz * range[i] + oz;
      const double gy = q.yy * hy + q.yz * hz, gz = q.yz * hy + q.zz * hz;
      const double g = hy * gy + hz * gz - 1.0;
      residuals[i] = w * g * r0 * 0.5;
      const double k = w * r0;
      set_jacobian(
          i, {w * (-1.0 - 0.5 * g), k * 0.5 * q0 * (hy * hy - hz * hz), k * q0 * hy * hz,
              k * range[i] * (gy * wy_a + gz * wz_a), k * range[i] * gy * wy_b, k * gy, k * gz});
    }
    return true;
  }
};

// Model ↔ parameters, relative to the model's own rotation (zero tilts).
Eigen::Matrix<double, kNumParameters, 1> ParametersOf(const EllipticCylinder& m) {
  const double q0 = 0.5 * (m.conic(0, 0) + m.conic(1, 1));
  Eigen::Matrix<double, kNumParameters, 1> x;
  x << 1.0 / std::sqrt(q0), (m.conic(0, 0) - m.conic(1, 1)) / (2.0 * q0), m.conic(0, 1) / q0, 0.0,
      0.0, m.offset.x(), m.offset.y();
  return x;
}

EllipticCylinder ModelOf(const Eigen::Matrix<double, kNumParameters, 1>& x,
                         const Eigen::Matrix3d& start) {
  EllipticCylinder m;
  m.rotation = (Eigen::AngleAxisd(x[4], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(x[3], Eigen::Vector3d::UnitY()))
                   .toRotationMatrix() *
               start;
  m.offset = {x[5], x[6]};
  const Conic<double> q = ConicFromParameters(x[0], x[1], x[2]);
  m.conic << q.yy, q.yz, q.yz, q.zz;
  return m;
}

template <int N>
class FixedCylinderFitter final : public CylinderFitter {
 public:
  using Cost = CylinderCost<N>;
  using Solver = ceres::TinySolver<Cost>;

  int capacity() const override { return N; }

  void SetPoints(const SampleSet& samples) override {
    cost_.count = std::min(samples.count, N);
    for (int i = 0; i < cost_.count; ++i) {
      const Eigen::Vector3d p = samples.samples[i].point.cast<double>();
      const double range = p.norm();
      cost_.range[i] = range;
      cost_.ux[i] = p.x() / range;
      cost_.uy[i] = p.y() / range;
      cost_.uz[i] = p.z() / range;
      cost_.weight[i] = 1.0;
    }
  }

  void SetWeight(int i, double weight) override {
    if (i >= 0 && i < cost_.count) cost_.weight[i] = weight;
  }

  CylinderFitSummary Fit(PoseResidual kind, int max_iterations, EllipticCylinder& model) override {
    cost_.kind = kind;
    cost_.SetStart(model.rotation);
    typename Solver::Parameters x = ParametersOf(model);
    solver_.options.max_num_iterations = max_iterations;
    // TinySolver's function tolerance is absolute (m² here): residuals are mm, costs ~1e-4.
    solver_.options.function_tolerance = 1e-14;
    solver_.options.gradient_tolerance = 1e-14;
    solver_.options.parameter_tolerance = kParameterTolerance;
    const auto& summary = solver_.Solve(cost_, &x);
    CylinderFitSummary out;
    out.iterations = summary.iterations;
    out.final_cost = summary.final_cost;
    out.converged = summary.status != Solver::HIT_MAX_ITERATIONS && x.allFinite() &&
                    std::isfinite(summary.final_cost) && x[0] > 0.0;
    if (x.allFinite()) model = ModelOf(x, cost_.start);
    return out;
  }

  void Residuals(const EllipticCylinder& model, PoseResidual kind, double* out) const override {
    for (int i = 0; i < cost_.count; ++i) {
      out[i] = PointResidual(
          model, kind, Eigen::Vector3d(cost_.ux[i], cost_.uy[i], cost_.uz[i]) * cost_.range[i]);
    }
  }

 private:
  Cost cost_;
  Solver solver_;
};

// Weighted algebraic (Kåsa) circle fit x² + y² + D x + E y + F = 0 of one band in the camera
// Y-Z plane; `keep` selects the points. Closed form: a 3×3 linear system.
bool KasaCircle(const SampleSet& s, int band, const Eigen::Vector2d* centre, double radius,
                double threshold, Eigen::Vector2d& centre_out, double& radius_out, double& mean_x) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  double sum_x = 0.0;
  int n = 0;
  for (int i = 0; i < s.count; ++i) {
    const BandSample& b = s.samples[i];
    if (b.band != band) continue;
    const Eigen::Vector2d yz = b.point.tail<2>().cast<double>();
    if (centre != nullptr && std::abs((yz - *centre).norm() - radius) > threshold) continue;
    const Eigen::Vector3d row(yz.x(), yz.y(), 1.0);
    ata += row * row.transpose();
    atb -= row * yz.squaredNorm();
    sum_x += b.point.x();
    ++n;
  }
  if (n < 3) return false;
  Eigen::FullPivLU<Eigen::Matrix3d> lu(ata);
  if (lu.rank() < 3) return false;
  const Eigen::Vector3d def = lu.solve(atb);
  centre_out = -0.5 * def.head<2>();
  const double r2 = centre_out.squaredNorm() - def.z();
  if (!(r2 > 0.0)) return false;
  radius_out = std::sqrt(r2);
  mean_x = sum_x / n;
  return true;
}

// Circle through three points (closed form); false when they are (nearly) collinear.
bool Circumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  Eigen::Vector2d& centre, double& radius) {
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double det = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(det) < 1e-9) return false;
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Eigen::Vector2d u((ac.y() * ab2 - ab.y() * ac2) / det, (ab.x() * ac2 - ac.x() * ab2) / det);
  centre = a + u;
  radius = u.norm();
  return true;
}

// A robust seed circle for one band: the circumcircle, among the triples of points a third of
// the band apart in cell order (i, i + n/3, i + 2n/3), that most points lie within kSeedInlierM
// of (ties: the smaller total deviation). Deterministic, n triples, no iteration; a minority of
// wrong points (up to a third or so) cannot outvote the wall.
bool SeedCircle(const SampleSet& s, int band, Eigen::Vector2d& centre, double& radius) {
  std::array<int, kMaxPosePoints> index{};
  int n = 0;
  for (int i = 0; i < s.count; ++i)
    if (s.samples[i].band == band) index[n++] = i;
  if (n < 3) return false;
  std::sort(index.begin(), index.begin() + n,
            [&](int a, int b) { return s.samples[a].cell < s.samples[b].cell; });
  auto yz = [&](int k) {
    return Eigen::Vector2d(s.samples[index[k % n]].point.tail<2>().cast<double>());
  };
  int best_inliers = 0;
  double best_deviation = 0.0;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector2d c;
    double r = 0.0;
    if (!Circumcircle(yz(i), yz(i + n / 3), yz(i + (2 * n) / 3), c, r)) continue;
    int inliers = 0;
    double deviation = 0.0;
    for (int k = 0; k < n; ++k) {
      const double d = std::abs((yz(k) - c).norm() - r);
      if (d < kSeedInlierM) {
        ++inliers;
        deviation += d;
      }
    }
    if (inliers > best_inliers || (inliers == best_inliers && deviation < best_deviation)) {
      best_inliers = inliers;
      best_deviation = deviation;
      centre = c;
      radius = r;
    }
  }
  return best_inliers >= 3;
}

double NormalizeHalfTurn(double angle) {  // to (-π/2, π/2]
  constexpr double kPi = std::numbers::pi;
  while (angle <= -0.5 * kPi) angle += kPi;
  while (angle > 0.5 * kPi) angle -= kPi;
  return angle;
}

}  // namespace

Eigen::Matrix2d EllipseConic(double a, double b, double psi) {
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(psi).toRotationMatrix();
  return r * Eigen::Vector2d(1.0 / (a * a), 1.0 / (b * b)).asDiagonal() * r.transpose();
}

void EllipseAxes(const Eigen::Matrix2d& conic, double& a, double& b, double& psi) {
  // conic = m·I + h·[[cos 2φ, sin 2φ], [sin 2φ, −cos 2φ]]: eigenvalues m ± h, and the smaller
  // one (the longer axis a) has its eigenvector at φ + π/2.
  const double m = 0.5 * (conic(0, 0) + conic(1, 1));
  const double d = 0.5 * (conic(0, 0) - conic(1, 1));
  const double h = std::hypot(d, conic(0, 1));
  a = 1.0 / std::sqrt(m - h);
  b = 1.0 / std::sqrt(m + h);
  psi = h > 1e-12 * m ? NormalizeHalfTurn(0.5 * std::atan2(conic(0, 1), d) + 0.5 * std::numbers::pi)
                      : 0.0;
}

double RayCylinderRange(const EllipticCylinder& cyl, const Eigen::Vector3d& dir) {
  const Eigen::Vector3d w = cyl.rotation * dir;
  const Conic<double> q{cyl.conic(0, 0), cyl.conic(0, 1), cyl.conic(1, 1)};
  const double oy = cyl.offset.x(), oz = cyl.offset.y();
  const double c = cyl.offset.dot(cyl.conic * cyl.offset) - 1.0;
  if (!(c < 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return RayWallRange(q, oy, oz, c, w.y(), w.z());
}

double PointResidual(const EllipticCylinder& cyl, PoseResidual kind, const Eigen::Vector3d& p) {
  const double range = p.norm();
  const Eigen::Vector3d u = p / range;
  const double r1[3] = {cyl.rotation(1, 0), cyl.rotation(1, 1), cyl.rotation(1, 2)};
  const double r2[3] = {cyl.rotation(2, 0), cyl.rotation(2, 1), cyl.rotation(2, 2)};
  const Conic<double> q{cyl.conic(0, 0), cyl.conic(0, 1), cyl.conic(1, 1)};
  const double oy = cyl.offset.x(), oz = cyl.offset.y();
  const double c = cyl.offset.dot(cyl.conic * cyl.offset) - 1.0;
  const double r0 = 1.0 / std::sqrt(0.5 * (q.yy + q.zz));
  return Residual(kind, r1, r2, oy, oz, q, c, r0, u.x(), u.y(), u.z(), range);
}

double RangeNoiseScale(const EllipticCylinder& cyl, const Eigen::Vector3d& p) {
  // From the model's wall point on p's ray, not from p itself: a weight that grew as the
  // measured range shrank would favour the points with negative range errors (a bias).
  const Eigen::Vector3d u = p.normalized();
  double range = RayCylinderRange(cyl, u);
  if (!std::isfinite(range)) range = p.norm();
  const Eigen::Vector3d w = cyl.rotation * u;
  const Eigen::Vector2d wall = range * w.tail<2>() + cyl.offset;
  const Eigen::Vector2d normal = (cyl.conic * wall).normalized();  // the wall's normal in Y-Z
  const double cos_incidence = std::abs(normal.dot(w.tail<2>()));
  return range * range / std::max(cos_incidence, 0.05);
}

std::array<double, 7> PointResidualJacobian(const EllipticCylinder& model, PoseResidual kind,
                                            const Eigen::Vector3d& p) {
  static_assert(kNumParameters == 7);
  CylinderCost<1> cost;
  const double range = p.norm();
  cost.count = 1;
  cost.range[0] = range;
  cost.ux[0] = p.x() / range;
  cost.uy[0] = p.y() / range;
  cost.uz[0] = p.z() / range;
  cost.weight[0] = 1.0;
  cost.kind = kind;
  cost.SetStart(model.rotation);
  const Eigen::Matrix<double, kNumParameters, 1> x = ParametersOf(model);
  double residual = 0.0;
  std::array<double, 7> jacobian{};
  cost(x.data(), &residual, jacobian.data());
  return jacobian;
}

std::array<double, 7> PointResidualJacobianAutoDiff(const EllipticCylinder& model,
                                                    PoseResidual kind, const Eigen::Vector3d& p) {
  using Jet = ceres::Jet<double, kNumParameters>;
  const Eigen::Matrix<double, kNumParameters, 1> x0 = ParametersOf(model);
  Jet x[kNumParameters];
  for (int j = 0; j < kNumParameters; ++j) x[j] = Jet(x0[j], j);
  using std::cos;
  using std::sin;
  // Rows Y and Z of Rz(x4)·Ry(x3), then times the model's rotation (the tilts' start).
  const Jet ca = cos(x[3]), sa = sin(x[3]), cb = cos(x[4]), sb = sin(x[4]);
  const Jet m1[3] = {sb * ca, cb, sb * sa};
  const Jet m2[3] = {-sa, Jet(0.0), ca};
  const Eigen::Matrix3d& start = model.rotation;
  Jet r1[3], r2[3];
  for (int j = 0; j < 3; ++j) {
    r1[j] = m1[0] * start(0, j) + m1[1] * start(1, j) + m1[2] * start(2, j);
    r2[j] = m2[0] * start(0, j) + m2[1] * start(1, j) + m2[2] * start(2, j);
  }
  const Conic<Jet> q = ConicFromParameters(x[0], x[1], x[2]);
  const Jet& oy = x[5];
  const Jet& oz = x[6];
  const Jet c = oy * (q.yy * oy + q.yz * oz) + oz * (q.yz * oy + q.zz * oz) - Jet(1.0);
  const double range = p.norm();
  const Jet r = Residual(kind, r1, r2, oy, oz, q, c, x[0], p.x() / range, p.y() / range,
                         p.z() / range, range);
  std::array<double, 7> jacobian{};
  for (int j = 0; j < kNumParameters; ++j) jacobian[j] = r.v[j];
  return jacobian;
}

bool AlignRollTo(const EllipticCylinder& in, const Eigen::Vector3d& down_camera, double min_sin,
                 EllipticCylinder& out) {
  const Eigen::Vector3d v = in.rotation * down_camera;
  const double perp = std::hypot(v.y(), v.z());
  if (!(perp > min_sin * v.norm()) || !(perp > 0.0)) return false;
  // Rx(γ) with (cos γ, sin γ) = (v_z, v_y)/|v_yz| turns (v_y, v_z) onto (0, |v_yz|).
  const double c = v.z() / perp, s = v.y() / perp;
  Eigen::Matrix2d g;
  g << c, -s, s, c;
  Eigen::Matrix3d rx = Eigen::Matrix3d::Identity();
  rx.bottomRightCorner<2, 2>() = g;
  out.rotation = rx * in.rotation;
  out.offset = g * in.offset;
  out.conic = g * in.conic * g.transpose();
  return true;
}

PipePose PoseFromCylinder(const EllipticCylinder& cyl) {
  const Eigen::Matrix3d& r = cyl.rotation;  // Rz(yaw)·Ry(pitch)·Rx(roll), docs/conventions.md
  PipePose pose;
  pose.pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  pose.yaw = std::atan2(r(1, 0), r(0, 0));
  pose.roll = std::atan2(r(2, 1), r(2, 2));
  pose.dy = cyl.offset.x();
  pose.dz = cyl.offset.y();
  double a = 0.0, b = 0.0, psi = 0.0;
  EllipseAxes(cyl.conic, a, b, psi);
  pose.d_max = 2.0 * a;
  pose.d_min = 2.0 * b;
  pose.ovality_angle = psi;
  return pose;
}

EllipticCylinder CylinderFromPose(const PipePose& pose) {
  EllipticCylinder cyl;
  cyl.rotation = pose.Rotation();
  cyl.offset = {pose.dy, pose.dz};
  cyl.conic = EllipseConic(0.5 * pose.d_max, 0.5 * pose.d_min, pose.ovality_angle);
  return cyl;
}

EllipticCylinder CylinderFromAxis(const Eigen::Vector3d& axis_point,
                                  const Eigen::Vector3d& axis_direction, double radius,
                                  const Eigen::Vector3d& down_camera) {
  Eigen::Vector3d ex = axis_direction.normalized();
  if (ex.x() < 0.0) ex = -ex;  // X_S points forward, the direction of travel
  Eigen::Vector3d ez = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& down : {down_camera, Eigen::Vector3d(Eigen::Vector3d::UnitZ()),
                                      Eigen::Vector3d(Eigen::Vector3d::UnitY())}) {
    const Eigen::Vector3d perp = down - down.dot(ex) * ex;
    if (down.allFinite() && perp.norm() > 0.1 * down.norm()) {
      ez = perp.normalized();
      break;
    }
  }
  const Eigen::Vector3d ey = ez.cross(ex);  // Y = Z × X
  EllipticCylinder cyl;
  cyl.rotation.row(0) = ex.transpose();
  cyl.rotation.row(1) = ey.transpose();
  cyl.rotation.row(2) = ez.transpose();
  cyl.offset = -(cyl.rotation * axis_point).tail<2>();
  cyl.conic = Eigen::Matrix2d::Identity() / (radius * radius);
  return cyl;
}

bool InitialCylinder(const SampleSet& samples, const Eigen::Vector3d& down_camera,
                     double outlier_threshold_m, EllipticCylinder& out) {
  Eigen::Vector3d centre[2];
  double radius[2];
  for (int band = 0; band < 2; ++band) {
    Eigen::Vector2d c;
    double r = 0.0, x = 0.0;
    if (!SeedCircle(samples, band, c, r)) return false;
    // Algebraic refits on the points near the seed (kSeedInlierM), then near the previous circle
    // by the points' own spread (4 robust σ, at most outlier_threshold_m).
    if (!KasaCircle(samples, band, &c, r, kSeedInlierM, c, r, x)) return false;
    for (int round = 0; round < kInitRefits; ++round) {
      std::array<double, kMaxPosePoints> spread{};
      int n = 0;
      for (int i = 0; i < samples.count; ++i) {
        const BandSample& b = samples.samples[i];
        if (b.band == band)
          spread[n++] = std::abs((b.point.tail<2>().cast<double>() - c).norm() - r);
      }
      std::nth_element(spread.begin(), spread.begin() + n / 2, spread.begin() + n);
      const double threshold = std::clamp(4.0 * 1.4826 * spread[n / 2], 1e-4, outlier_threshold_m);
      Eigen::Vector2d c_new;
      double r_new = 0.0, x_new = 0.0;
      if (!KasaCircle(samples, band, &c, r, threshold, c_new, r_new, x_new)) break;
      c = c_new;
      r = r_new;
      x = x_new;
    }
    centre[band] = {x, c.x(), c.y()};
    radius[band] = r;
  }
  const Eigen::Vector3d axis = centre[1] - centre[0];
  if (!(axis.x() > 0.0)) return false;
  out = CylinderFromAxis(centre[0], axis, 0.5 * (radius[0] + radius[1]), down_camera);
  return true;
}

std::unique_ptr<CylinderFitter> CylinderFitter::Create(int capacity) {
  if (capacity <= 64) return std::make_unique<FixedCylinderFitter<64>>();
  if (capacity <= 128) return std::make_unique<FixedCylinderFitter<128>>();
  static_assert(kMaxPosePoints == 256);
  return std::make_unique<FixedCylinderFitter<256>>();
}

}  // namespace etde
