#include "etde/cylinder_fitter.h"

#include <ceres/jet.h>
#include <ceres/tiny_solver.h>

#include <Eigen/Geometry>
#include <cmath>

#include "cylinder_residual.h"

namespace etde {

namespace {

using cylinder_residual::Conic;
using cylinder_residual::ConicFromParameters;
using cylinder_residual::RayWallRange;
using cylinder_residual::Residual;

constexpr int kNumParameters = 7;  // r0, k1, k2, tilt_y, tilt_z, offset_y, offset_z
// LM stops when a step is shorter than this fraction of |x| (x ≈ (r0, ..., offsets), |x| ≈ r0):
// 1e-6 of a 0.24 m radius is 0.24 µm and 0.24 µrad of tilt, three orders below the accuracy
// targets (1 mm, 0.3°); a tighter stop only buys Jacobian evaluations.
constexpr double kParameterTolerance = 1e-6;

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

}  // namespace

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

std::unique_ptr<CylinderFitter> CylinderFitter::Create(int capacity) {
  if (capacity <= 64) return std::make_unique<FixedCylinderFitter<64>>();
  if (capacity <= 128) return std::make_unique<FixedCylinderFitter<128>>();
  static_assert(kMaxPosePoints == 256);
  return std::make_unique<FixedCylinderFitter<256>>();
}

}  // namespace etde
