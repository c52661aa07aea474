// One-bounce multipath (core/include/etde/tof_multipath.h) against closed forms and a
// brute-force integral, its energy and reciprocity properties, and the surface effects
// (welds, reflectivity patches, saturation) against their closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <vector>

#include "etde/sim/rng.h"
#include "etde/sim/simulator.h"
#include "etde/tof_multipath.h"
#include "sim_test_util.h"

namespace etde::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// Patches tessellating the cap of half-angle `alpha` about +X of a sphere of radius R centred
// on the lens (the lens lights and sees the inside of the sphere).
std::vector<WallPatch> SphereCap(double radius, double alpha, double albedo, int rings) {
  std::vector<WallPatch> out;
  const double dg = alpha / rings;
  for (int i = 0; i < rings; ++i) {
    const double g = (i + 0.5) * dg;
    const int sectors = std::max(8, static_cast<int>(std::ceil(2.0 * kPi * std::sin(g) / dg)));
    const double dpsi = 2.0 * kPi / sectors;
    // Exact solid angle of the ring cell: (cos g0 − cos g1) dψ.
    const double omega = (std::cos(i * dg) - std::cos((i + 1) * dg)) * dpsi;
    for (int j = 0; j < sectors; ++j) {
      const double psi = (j + 0.5) * dpsi;
      const Eigen::Vector3d u(std::cos(g), std::sin(g) * std::cos(psi),
                              std::sin(g) * std::sin(psi));
      out.push_back({radius * u, -u, albedo, omega});
    }
  }
  return out;
}

// Inside a sphere cos θ_P cos θ_X / (π d²) = 1 / (4π R²) for every pair, and the cap's area
// element at chord d from its pole is 2π d dd, so the pole's indirect sum is closed form:
//   S = ρ / (4π R⁴) e^{iκR} ∫₀^D 2π d e^{iκd} dd,  D = 2R sin(α/2).
std::complex<double> SpherePoleClosedForm(double radius, double alpha, double albedo,
                                          double kappa) {
  const double big_d = 2.0 * radius * std::sin(0.5 * alpha);
  const std::complex<double> i(0.0, 1.0);
  const std::complex<double> integral =
      std::exp(i * kappa * big_d) * (big_d / (i * kappa) + 1.0 / (kappa * kappa)) -
      1.0 / (kappa * kappa);
  return albedo / (4.0 * kPi * std::pow(radius, 4)) * std::exp(i * kappa * radius) * 2.0 * kPi *
         integral;
}

TEST(OneBounceKernel, SphereCapMatchesClosedForm) {
  const double radius = 0.5;
  const double alpha = 0.6;
  const double kappa = 2.0 * kPi * 108.3586e6 / kSpeedOfLight;
  const std::vector<WallPatch> cap = SphereCap(radius, alpha, 0.4, 400);
  const std::array<double, 1> k{kappa};
  std::array<std::complex<double>, 1> sum{};
  IndirectSum(cap, Eigen::Vector3d(radius, 0.0, 0.0), -Eigen::Vector3d::UnitX(), k, sum);
  const std::complex<double> expected = SpherePoleClosedForm(radius, alpha, 0.4, kappa);
  EXPECT_LT(std::abs(sum[0] - expected), 1e-3 * std::abs(expected)) << sum[0] << " vs " << expected;
}

TEST(OneBounceKernel, WholeSphereViewFactorIsOne) {
  // Energy: the view factor from a wall point to the whole enclosure is 1; inside a sphere
  // Σ Ω_P T = Σ A_P T / R² = 1 / R².
  const double radius = 0.3;
  const std::vector<WallPatch> sphere = SphereCap(radius, kPi, 1.0, 600);
  const std::array<double, 1> k{1e-9};
  std::array<std::complex<double>, 1> sum{};
  const Eigen::Vector3d x = radius * Eigen::Vector3d(0.3, -0.4, std::sqrt(0.75)).normalized();
  IndirectSum(sphere, x, -x.normalized(), k, sum);
  EXPECT_NEAR(std::abs(sum[0]) * radius * radius, 1.0, 2e-3);
}

TEST(OneBounceKernel, OpenPipeViewFactorBelowOne) {
  // A point on the wall of an open cylinder 40 radii long, at its middle: the view factor to
  // the wall is below 1 (light leaves through the ends) and close to it.
  const double r = 0.25;
  const int n_axial = 4000;
  const int n_around = 360;
  const double length = 40.0 * r;
  const double dx = length / n_axial;
  const double da = 2.0 * kPi / n_around;
  double view = 0.0;
  const Eigen::Vector3d x(0.0, r, 0.0);
  const Eigen::Vector3d n_x(0.0, -1.0, 0.0);
  for (int i = 0; i < n_axial; ++i) {
    const double px = -0.5 * length + (i + 0.5) * dx;
    for (int j = 0; j < n_around; ++j) {
      const double a = (j + 0.5) * da;
      const Eigen::Vector3d p(px, r * std::cos(a), r * std::sin(a));
      const Eigen::Vector3d n_p(0.0, -std::cos(a), -std::sin(a));
      view += LambertTransfer(p, n_p, x, n_x) * r * da * dx;
    }
  }
  // Closed form for the two ends (discs of radius r at distance L/2): each takes
  // 1/2 · (1 + h²/(2r²) − h/r ·√(1 + h²/(4r²)))... well below 1 %; the rest sees the wall.
  EXPECT_GT(view, 0.97);
  EXPECT_LE(view, 1.0);
}

TEST(OneBounceKernel, ReciprocityAndZeroAlbedo) {
  Rng rng(7, 0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d p(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Vector3d x(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Vector3d n_p =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const Eigen::Vector3d n_x =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const double forward = LambertTransfer(p, n_p, x, n_x);
    EXPECT_DOUBLE_EQ(forward, LambertTransfer(x, n_x, p, n_p));
    EXPECT_GE(forward, 0.0);
  }
  const std::vector<WallPatch> dark = SphereCap(0.4, 1.0, 0.0, 50);
  const std::array<double, 2> kappa{2.0, 3.0};
  std::array<std::complex<double>, 2> sum{{{1.0, 1.0}, {1.0, 1.0}}};
  IndirectSum(dark, Eigen::Vector3d(0.4, 0.0, 0.0), -Eigen::Vector3d::UnitX(), kappa, sum);
  EXPECT_EQ(sum[0], std::complex<double>(0.0, 0.0));
  EXPECT_EQ(sum[1], std::complex<double>(0.0, 0.0));
}

TEST(Unwrap, TwoFrequencyRangeRecoveredOverTheWholeMode) {
  const std::array<double, 2> f{108.3586e6, 90.2989e6};
  for (double r = 0.05; r < 8.25; r += 0.0173) {
    std::array<double, 2> phase{};
    for (int k = 0; k < 2; ++k) {
      const double phi = 4.0 * kPi * f[k] * r / kSpeedOfLight;
      phase[k] = std::fmod(phi, 2.0 * kPi);
    }
    EXPECT_NEAR(UnwrapRange(f, phase, 8.3), r, 1e-9) << r;
  }
}

// A long straight pipe, the camera on its axis, every sensor effect off but one_bounce.
Scenario OnAxisPipe(double albedo) {
  Scenario s;
  s.segments = {Segment::Straight(20.0)};
  testing::PhysicsOff(s);
  testing::NoWobble(s);
  s.pipe.reflectivity = albedo;
  s.physics.multipath = true;
  s.physics.multipath_model = MultipathModel::kOneBounce;
  return s;
}

struct Pixel {
  int row;
  int col;
};

// Brute force: the lit wall sampled through `oversample`² sub-rays per pixel (no patches, no
// interpolation, the cylinder intersected in closed form), the phasor sum at each frequency,
// and the range of the f²-weighted phases. The pixels' biases are far below an ambiguity
// interval, so each frequency's range is t + arg(total e^{−2iκt}) / (2κ).
double BruteForceRange(const Simulator& sim, const Scenario& s, double station, Pixel px,
                       int oversample) {
  const CameraParams& cam = sim.camera();
  const double r = 0.5 * s.pipe.d_max_m;
  const double ahead = sim.run_length_m() - station;
  const int w = cam.width * oversample;
  const int h = cam.height * oversample;
  const double fx = 0.5 * w / std::tan(0.5 * cam.hfov);
  const double fy = 0.5 * h / std::tan(0.5 * cam.vfov);
  const Eigen::Vector3d d_x = sim.PixelRay(px.row, px.col);
  const double t_x = testing::CircleExit(Eigen::Vector3d::Zero(), d_x, r);
  const Eigen::Vector3d x = t_x * d_x;
  const Eigen::Vector3d n_x = -Eigen::Vector3d(0.0, x.y(), x.z()).normalized();
  const std::array<double, 2> f{s.physics.multipath_frequency_1_hz,
                                s.physics.multipath_frequency_2_hz};
  std::array<std::complex<double>, 2> indirect{};
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const Eigen::Vector3d d =
          Eigen::Vector3d(1.0, (col + 0.5 - 0.5 * w) / fx, (row + 0.5 - 0.5 * h) / fy).normalized();
      const double t = r / std::hypot(d.y(), d.z());
      if (t * d.x() > ahead) continue;  // past the pipe's end: nothing lit
      const Eigen::Vector3d p = t * d;
      const Eigen::Vector3d n_p = -Eigen::Vector3d(0.0, p.y(), p.z()).normalized();
      const double omega = std::pow(d.x(), 3) / (fx * fy);
      const double weight = s.pipe.reflectivity * omega * LambertTransfer(p, n_p, x, n_x);
      const double path = t + (x - p).norm();
      for (int k = 0; k < 2; ++k) {
        indirect[k] += std::polar(weight, 2.0 * kPi * f[k] / kSpeedOfLight * path);
      }
    }
  }
  const double a_direct = s.pipe.reflectivity * std::abs(d_x.dot(n_x)) / (t_x * t_x);
  double sum = 0.0;
  double weights = 0.0;
  for (int k = 0; k < 2; ++k) {
    const double kappa = 2.0 * kPi * f[k] / kSpeedOfLight;
    // Relative to the direct path: direct a_d, indirect ρ_X S e^{iκ(t_X − 2 t_X)}.
    const std::complex<double> rel =
        a_direct + s.pipe.reflectivity * indirect[k] * std::polar(1.0, -kappa * t_x);
    sum += f[k] * f[k] * (t_x + std::arg(rel) / (2.0 * kappa));
    weights += f[k] * f[k];
  }
  return sum / weights;
}

TEST(OneBounceRender, CylinderFromItsAxisMatchesBruteForce) {
  Scenario s = OnAxisPipe(0.5);
  // 160 × 120 pixels: patches of 5 px and nodes every 3 px are the same angles as the
  // defaults (20 px, 10 px) at 640 × 480.
  s.physics.multipath_patch_px = 5;
  s.physics.multipath_receiver_px = 3;
  const Simulator sim(s, testing::SmallCamera(), 1);
  Frame frame;
  FrameTruth truth;
  const double station = 2.0;
  sim.Render(station, 0, frame, truth);
  const double r = 0.5 * s.pipe.d_max_m;
  for (const Pixel px : {Pixel{60, 2}, Pixel{60, 40}, Pixel{10, 80}, Pixel{100, 120}, Pixel{60, 94},
                         Pixel{30, 30}}) {
    const PointXYZI& q = frame.points[px.row * 160 + px.col];
    ASSERT_TRUE(q.valid());
    const double simulated = std::sqrt(double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z);
    const double exact =
        testing::CircleExit(Eigen::Vector3d::Zero(), sim.PixelRay(px.row, px.col), r);
    const double brute = BruteForceRange(sim, s, station, px, 4);
    const double bias = brute - exact;
    // Multipath lengthens every range here (all indirect paths are longer).
    EXPECT_GT(bias, 0.0);
    // The patch model agrees with the brute force to 10 % of the bias (+ 0.2 mm) out to the
    // ETDE band's ranges (the pixel (60, 94) sees the wall 1.96 m away); measured: within 2 %.
    EXPECT_NEAR(simulated - exact, bias, 0.1 * bias + 2e-4)
        << "pixel " << px.row << "," << px.col << " range " << exact;
    std::printf("pixel %3d,%3d range %.3f m: bias %.2f mm (brute force %.2f mm)\n", px.row, px.col,
                exact, 1e3 * (simulated - exact), 1e3 * bias);
  }
}

TEST(OneBounceRender, BiasScalesWithAlbedo) {
  // indirect ∝ ρ², direct ∝ ρ: the range bias is linear in the albedo while the indirect
  // phasor is small beside the direct one (arg(1 + ε) ≈ Im ε).
  const double station = 2.0;
  std::array<double, 2> bias{};
  const std::array<double, 2> albedo{0.08, 0.008};
  for (int k = 0; k < 2; ++k) {
    Scenario s = OnAxisPipe(albedo[k]);
    s.physics.multipath_patch_px = 5;
    s.physics.multipath_receiver_px = 3;
    const Simulator sim(s, testing::SmallCamera(), 1);
    Frame frame;
    FrameTruth truth;
    sim.Render(station, 0, frame, truth);
    const PointXYZI& q = frame.points[60 * 160 + 40];
    const double t =
        testing::CircleExit(Eigen::Vector3d::Zero(), sim.PixelRay(60, 40), 0.5 * s.pipe.d_max_m);
    bias[k] = std::sqrt(double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z) - t;
  }
  EXPECT_GT(bias[0], 1e-3);
  EXPECT_NEAR(bias[1], bias[0] / 10.0, 0.05 * bias[0] / 10.0 + 2e-6);
}

TEST(OneBounceRender, DeterministicWithEverySurfaceEffect) {
  Scenario s = testing::Prototype();
  s.physics.multipath = true;
  s.physics.multipath_model = MultipathModel::kOneBounce;
  s.physics.welds = true;
  s.physics.reflectivity_patches = true;
  s.physics.saturation = true;
  const Simulator a(s, testing::SmallCamera(), 3);
  const Simulator b(s, testing::SmallCamera(), 3);
  Frame fa;
  Frame fb;
  FrameTruth t;
  for (double station : {3.0, 5.9, 13.2}) {
    a.Render(station, 9, fa, t);
    b.Render(station, 9, fb, t);
    ASSERT_EQ(fa.points.size(), fb.points.size());
    EXPECT_EQ(std::memcmp(fa.points.data(), fb.points.data(), fa.points.size() * sizeof(PointXYZI)),
              0)
        << station;
  }
}

}  // namespace
}  // namespace etde::sim
