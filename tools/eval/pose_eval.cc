// etde-pose-eval: the §4.1 pose-fit evaluation table. Runs the along-ray fit, the canonical
// residual fit and PCL's RANSAC cylinder on the same simulated straight-pipe frames over a sweep
// of poses (roll all around, pitch/yaw up to ±3°, offsets up to ±30 mm, ovality up to 1 %) and
// prints, per method, diameter errors (median, 95th percentile, bias), pitch/yaw/roll and offset
// errors, failures by reason and the time per frame; then the diameter bias of both residuals
// at several noise scales (default 1, 4, 8) and their ratio.
//   etde-pose-eval [--sequences 40] [--frames 30] [--seed 1] [--source sim|closed-form]
//                  [--bias-noise 1,4,8] [--no-bias]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "etde/bench/pcl_cylinder_baseline.h"
#include "etde/io/cli.h"
#include "etde/io/config.h"
#include "etde/io/errors.h"
#include "etde/pose_estimator.h"
#include "etde/sim/scenario.h"
#include "etde/sim/simulator.h"
#ifdef ETDE_HAVE_CLOSED_FORM
#include "support/pipe_raycast.h"
#endif

namespace etde {
namespace {

constexpr double kNominalDiameter = 0.4842;  // 20-inch prototype, r 242.1 mm (Table 4)

struct Options {
  int sequences = 40;
  int frames = 30;
  std::uint64_t seed = 1;
  std::string source = "sim";
  double noise_scale = 1.0;
  bool pcl = true;
  bench::PclCylinderOptions pcl_options;
  bool quiet = false;
  // The bias table: the same sweep, along-ray and canonical only, at each of these noise scales.
  std::vector<double> bias_noise_scales{1.0, 4.0, 8.0};
  bool bias = true;
};

// One straight-pipe sequence of the sweep: the pipe and the PIG's motion along it.
struct SequenceSpec {
  double d_max = 0, d_min = 0, ovality_angle = 0;
  double roll = 0;
  double pitch_amplitude = 0, pitch_phase = 0, yaw_amplitude = 0, yaw_phase = 0;
  double dy = 0, dz = 0;
};

SequenceSpec DrawSequence(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SequenceSpec s;
  const double ovality = 0.01 * u(rng);  // (D_max − D_min) / D_max in [0, 1 %]
  s.d_max = kNominalDiameter * (1.0 + 0.5 * ovality);
  s.d_min = s.d_max * (1.0 - ovality);
  s.ovality_angle = std::numbers::pi * (u(rng) - 0.5);
  s.roll = 2.0 * std::numbers::pi * (u(rng) - 0.5);
  s.pitch_amplitude = DegToRad(3.0) * u(rng);
  s.pitch_phase = 2.0 * std::numbers::pi * u(rng);
  s.yaw_amplitude = DegToRad(3.0) * u(rng);
  s.yaw_phase = 2.0 * std::numbers::pi * u(rng);
  s.dy = 0.025 * (2.0 * u(rng) - 1.0);  // mean offset; the wobble adds up to ±5 mm
  s.dz = 0.025 * (2.0 * u(rng) - 1.0);
  return s;
}

// Frame source: the project's simulator (default physics), or the closed-form ray cast of the
// test support with its default noise (1 mm + 3 mm·ρ², 0.5 % flying pixels, 2 % dropouts).
class FrameSource {
 public:
  FrameSource(const Options& options, const Params& params) : options_(options), params_(params) {}

  void StartSequence(const SequenceSpec& spec, std::uint64_t seed) {
    spec_ = spec;
    seed_ = seed;
    if (options_.source != "sim") return;
    sim::Scenario scenario;
    scenario.name = "pose_eval";
    scenario.pipe.d_max_m = spec.d_max;
    scenario.pipe.d_min_m = spec.d_min;
    scenario.pipe.ovality_angle = spec.ovality_angle;
    scenario.segments = {sim::Segment::Straight(40.0)};
    scenario.trajectory.roll = spec.roll;
    scenario.trajectory.pitch_amplitude = spec.pitch_amplitude;
    scenario.trajectory.pitch_phase = spec.pitch_phase;
    scenario.trajectory.yaw_amplitude = spec.yaw_amplitude;
    scenario.trajectory.yaw_phase = spec.yaw_phase;
    scenario.trajectory.dy_offset_m = spec.dy;
    scenario.trajectory.dz_offset_m = spec.dz;
    scenario.physics.depth_noise_scale = options_.noise_scale;
    scenario.camera = params_.camera;
    const std::string problem = sim::CheckScenario(scenario);
    if (!problem.empty()) throw std::runtime_error("pose sweep scenario: " + problem);
    simulator_.emplace(scenario, params_.camera, seed);
  }

  // Frame k of the sequence (0.05 m apart: 0.5 m/s at 10 Hz, §6.1), with its true pose.
  void Render(int k, Frame& frame, PipePose& truth) {
    const double station = 2.0 + 0.05 * k;
    if (options_.source == "sim") {
      simulator_->Render(station, static_cast<std::uint64_t>(k), frame, sim_truth_);
      truth = sim_truth_.pose;
      return;
    }
#ifdef ETDE_HAVE_CLOSED_FORM
    // The same trajectory model as the simulator's defaults (wavelengths 1.7 / 2.3 m pitch/yaw,
    // 1.3 / 1.9 m offsets with 5 mm amplitude).
    const double tau = 2.0 * std::numbers::pi;
    truth = PipePose{};
    truth.d_max = spec_.d_max;
    truth.d_min = spec_.d_min;
    truth.ovality_angle = spec_.ovality_angle;
    truth.roll = spec_.roll;
    truth.pitch = spec_.pitch_amplitude * std::sin(tau * station / 1.7 + spec_.pitch_phase);
    truth.yaw = spec_.yaw_amplitude * std::sin(tau * station / 2.3 + spec_.yaw_phase);
    truth.dy = spec_.dy + 0.005 * std::sin(tau * station / 1.3);
    truth.dz = spec_.dz + 0.005 * std::sin(tau * station / 1.9 + 0.25 * std::numbers::pi);
    test::RaycastNoise noise = test::RaycastNoise::Default();
    noise.sigma0_m *= options_.noise_scale;
    noise.sigma2_m *= options_.noise_scale;
    test::RenderStraightPipe(params_.camera, truth, noise, seed_ * 100003 + k, frame);
#else
    (void)k;
    (void)frame;
    (void)truth;
    throw std::runtime_error("--source closed-form: built without the test support");
#endif
  }

 private:
  Options options_;
  Params params_;
  SequenceSpec spec_;
  std::uint64_t seed_ = 0;
  std::optional<sim::Simulator> simulator_;
  sim::FrameTruth sim_truth_;
};

struct Errors {
  std::vector<double> d_max, d_min, d_mean, d_mean_signed, pitch, yaw, roll, dy, dz, time_ms;
  std::vector<double> iterations;
  std::map<std::string, int> failures;
  int frames = 0;
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

double StandardError(const std::vector<double>& v) {
  if (v.size() < 2) return std::nan("");
  const double m = Mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
}

void Score(const PoseResult& r, const PipePose& truth, double ms, Errors& e) {
  ++e.frames;
  e.time_ms.push_back(ms);
  if (!r.ok()) {
    ++e.failures[std::string(ToString(r.status))];
    return;
  }
  const PipePose& p = r.pose;
  e.iterations.push_back(r.iterations);
  e.d_max.push_back(std::abs(p.d_max - truth.d_max) * 1e3);
  e.d_min.push_back(std::abs(p.d_min - truth.d_min) * 1e3);
  const double mean_error = 0.5 * (p.d_max + p.d_min - truth.d_max - truth.d_min) * 1e3;
  e.d_mean.push_back(std::abs(mean_error));
  e.d_mean_signed.push_back(mean_error);
  e.pitch.push_back(std::abs(RadToDeg(p.pitch - truth.pitch)));
  e.yaw.push_back(std::abs(RadToDeg(p.yaw - truth.yaw)));
  e.roll.push_back(std::abs(std::remainder(RadToDeg(p.roll - truth.roll), 360.0)));
  e.dy.push_back(std::abs(p.dy - truth.dy) * 1e3);
  e.dz.push_back(std::abs(p.dz - truth.dz) * 1e3);
}

void PrintTable(const std::vector<std::pair<std::string, Errors>>& rows) {
  std::printf("\n%-12s %6s %5s | %-13s %-13s %-13s %-15s | %-11s %-11s %-11s | %-11s %-11s | %s\n",
              "method", "frames", "fail", "|dDmax| mm", "|dDmin| mm", "|dDmean| mm",
              "Dmean bias mm", "pitch deg", "yaw deg", "roll deg", "dy mm", "dz mm",
              "time ms / LM iterations");
  std::printf("%-12s %6s %5s | %-13s %-13s %-13s %-15s | %-11s %-11s %-11s | %-11s %-11s | %s\n",
              "", "", "", "med / p95", "med / p95", "med / p95", "mean ± se", "med / p95",
              "med / p95", "med / p95", "med / p95", "med / p95", "med / mean");
  for (const auto& [name, e] : rows) {
    int failures = 0;
    for (const auto& [reason, n] : e.failures) failures += n;
    auto pair = [](const std::vector<double>& v, const char* fmt) {
      char buf[64];
      std::snprintf(buf, sizeof buf, fmt, Percentile(v, 0.5), Percentile(v, 0.95));
      return std::string(buf);
    };
    char bias[64];
    std::snprintf(bias, sizeof bias, "%+.3f ± %.3f", Mean(e.d_mean_signed),
                  StandardError(e.d_mean_signed));
    std::printf(
        "%-12s %6d %5d | %-13s %-13s %-13s %-15s | %-11s %-11s %-11s | %-11s %-11s | %.3f / %.1f\n",
        name.c_str(), e.frames, failures, pair(e.d_max, "%.2f / %.2f").c_str(),
        pair(e.d_min, "%.2f / %.2f").c_str(), pair(e.d_mean, "%.2f / %.2f").c_str(), bias,
        pair(e.pitch, "%.3f / %.3f").c_str(), pair(e.yaw, "%.3f / %.3f").c_str(),
        pair(e.roll, "%.3f / %.3f").c_str(), pair(e.dy, "%.2f / %.2f").c_str(),
        pair(e.dz, "%.2f / %.2f").c_str(), Percentile(e.time_ms, 0.5), Mean(e.iterations));
  }
  for (const auto& [name, e] : rows) {
    if (e.failures.empty()) continue;
    std::printf("failures of %s:", name.c_str());
    for (const auto& [reason, n] : e.failures) std::printf(" %s %d", reason.c_str(), n);
    std::printf("\n");
  }
}

// The targets for the along-ray fit, each with the measured figure.
void PrintTargets(const Errors& ray, const Errors& canonical) {
  auto line = [](const char* what, double value, double target) {
    std::printf("  %-44s %8.3f  (target <= %.3f)  %s\n", what, value, target,
                value <= target ? "met" : "NOT met");
  };
  std::printf("\nalong_ray targets:\n");
  std::vector<double> d_all = ray.d_max;
  d_all.insert(d_all.end(), ray.d_min.begin(), ray.d_min.end());
  line("|D error| median, D_max and D_min (mm)", Percentile(d_all, 0.5), 1.0);
  line("|D error| 95th, D_max and D_min (mm)", Percentile(d_all, 0.95), 3.0);
  line("pitch 95th (deg)", Percentile(ray.pitch, 0.95), 0.3);
  line("yaw 95th (deg)", Percentile(ray.yaw, 0.95), 0.3);
  line("roll 95th (deg)", Percentile(ray.roll, 0.95), 0.5);
  line("dy 95th (mm)", Percentile(ray.dy, 0.95), 3.0);
  line("dz 95th (mm)", Percentile(ray.dz, 0.95), 3.0);
  const double b_ray = std::abs(Mean(ray.d_mean_signed));
  const double b_can = std::abs(Mean(canonical.d_mean_signed));
  std::printf("  %-44s %8.3f  (canonical %.3f mm; target ratio <= 0.333)  %s\n",
              "|Dmean bias| along_ray / canonical", b_ray / b_can, b_can,
              b_ray <= b_can / 3.0 ? "met" : "NOT met");
  if (b_can < 2.0 * StandardError(canonical.d_mean_signed)) {
    std::printf(
        "  (the canonical bias is within 2 standard errors of zero at this noise, so the "
        "ratio is not significant; try --noise-scale 4)\n");
  }
}

struct SweepErrors {
  Errors ray, canonical, pcl;
};

// The sweep: `options.sequences` straight-pipe sequences of `options.frames` frames, both
// residuals (and PCL when `with_pcl`) on the same frames. `label` prefixes the progress line.
SweepErrors RunSweep(const Options& options, const Params& base, bool with_pcl,
                     const std::string& label) {
  Params ray_params = base, canonical_params = base;
  ray_params.pose.residual = PoseResidual::kAlongRay;
  canonical_params.pose.residual = PoseResidual::kCanonical;
  PipePoseEstimator ray(ray_params), canonical(canonical_params);
  std::optional<bench::PclCylinderBaseline> pcl;
  if (with_pcl) pcl.emplace(base, options.pcl_options);
  FrameSource source(options, base);
  SweepErrors e;
  Frame frame;
  PipePose truth;
  std::mt19937_64 rng(options.seed);
  const int total = options.sequences * options.frames;
  using Clock = std::chrono::steady_clock;
  auto ms_since = [](Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  };
  for (int s = 0; s < options.sequences; ++s) {
    source.StartSequence(DrawSequence(rng), options.seed * 1000 + s);
    ray.Reset();  // a new pipe: no warm start across sequences
    canonical.Reset();
    for (int k = 0; k < options.frames; ++k) {
      source.Render(k, frame, truth);
      auto t0 = Clock::now();
      const PoseResult& r = ray.Estimate(frame);
      Score(r, truth, ms_since(t0), e.ray);
      t0 = Clock::now();
      const PoseResult& c = canonical.Estimate(frame);
      Score(c, truth, ms_since(t0), e.canonical);
      if (pcl) {
        t0 = Clock::now();
        const PoseResult p = pcl->Estimate(frame);
        Score(p, truth, ms_since(t0), e.pcl);
      }
      const int done = s * options.frames + k + 1;
      if (!options.quiet && (done % 20 == 0 || done == total))
        std::fprintf(stderr, "\retde-pose-eval: %sframe %d / %d", label.c_str(), done, total);
    }
  }
  if (!options.quiet) std::fprintf(stderr, "\n");
  return e;
}

int Failures(const Errors& e) {
  int n = 0;
  for (const auto& [reason, count] : e.failures) n += count;
  return n;
}

// The Done-when's bias criterion at several noise levels: the mean signed D error of each
// residual on the same frames, and their ratio (target: along-ray at most a third of canonical).
// A ratio is only meaningful where the canonical bias is clearly non-zero (> 2 standard errors).
// The configured pose.outlier_threshold_m is a cap in metres; at several times the default noise
// the far band's range noise (σ ≈ 4 mm · scale at grazing incidence) reaches it and frames fail
// as too_many_outliers, so above scale 1 each level is also run with the cap scaled with the
// noise (the same gate in units of σ), which leaves the residuals themselves to compare.
// `main`: the main table's sweep (at options.noise_scale, configured gate), reused for that row.
void PrintBiasTable(const Options& options, const Params& base, const SweepErrors& main) {
  struct Row {
    double scale = 1.0;
    double threshold = 0.0;
    SweepErrors e;
  };
  std::vector<Row> rows;
  for (double scale : options.bias_noise_scales) {
    for (const bool scaled_gate : {false, true}) {
      if (scaled_gate && !(scale > 1.0)) continue;
      Options o = options;
      o.noise_scale = scale;
      Params p = base;
      if (scaled_gate) p.pose.outlier_threshold_m *= scale;
      if (!scaled_gate && scale == options.noise_scale) {
        rows.push_back({scale, p.pose.outlier_threshold_m, main});
        continue;
      }
      char label[64];
      std::snprintf(label, sizeof label, "bias table, noise x%g, gate %.3f m: ", scale,
                    p.pose.outlier_threshold_m);
      rows.push_back({scale, p.pose.outlier_threshold_m, RunSweep(o, p, false, label)});
    }
  }
  std::printf(
      "\nDmean bias (mean signed (D_max+D_min)/2 error, mm) by noise scale, %d x %d frames:\n",
      options.sequences, options.frames);
  std::printf("%-7s %-9s | %-16s %5s | %-16s %5s | %-8s %s\n", "noise", "gate m", "along_ray",
              "fail", "canonical", "fail", "ratio", "target ratio <= 0.333");
  for (const Row& row : rows) {
    const double b_ray = Mean(row.e.ray.d_mean_signed);
    const double b_can = Mean(row.e.canonical.d_mean_signed);
    const double se_can = StandardError(row.e.canonical.d_mean_signed);
    char ray[32], can[32];
    std::snprintf(ray, sizeof ray, "%+.3f ± %.3f", b_ray, StandardError(row.e.ray.d_mean_signed));
    std::snprintf(can, sizeof can, "%+.3f ± %.3f", b_can, se_can);
    const double ratio = std::abs(b_ray) / std::abs(b_can);
    const char* verdict = !(std::abs(b_can) > 2.0 * se_can)
                              ? "not significant (canonical bias within 2 se of 0)"
                          : std::abs(b_ray) <= std::abs(b_can) / 3.0 ? "met"
                                                                     : "NOT met";
    std::printf("x%-6g %-9.3f | %-16s %5d | %-16s %5d | %-8.3f %s\n", row.scale, row.threshold, ray,
                Failures(row.e.ray), can, Failures(row.e.canonical), ratio, verdict);
  }
}

int Run(const Options& options, const Params& base) {
  const SweepErrors e = RunSweep(options, base, options.pcl, "");
  const bench::PclCylinderOptions& po = options.pcl_options;
  std::printf(
      "etde-pose-eval: source %s, %d sequences x %d frames, seed %llu, noise scale %.2f, "
      "M %d; PCL: skip %d, k %d, threshold %.3f m, normal weight %.2f, %d iterations\n",
      options.source.c_str(), options.sequences, options.frames,
      static_cast<unsigned long long>(options.seed), options.noise_scale, base.pose.num_points,
      po.point_skip, po.normal_neighbours, po.distance_threshold_m, po.normal_distance_weight,
      po.max_iterations);
  std::vector<std::pair<std::string, Errors>> rows{{"along_ray", e.ray},
                                                   {"canonical", e.canonical}};
  if (options.pcl) rows.emplace_back("pcl_ransac", e.pcl);
  PrintTable(rows);
  PrintTargets(e.ray, e.canonical);
  std::fflush(stdout);
  if (options.bias && !options.bias_noise_scales.empty()) PrintBiasTable(options, base, e);
  return io::kExitOk;
}

}  // namespace
}  // namespace etde

int main(int argc, char** argv) {
  CLI::App app{
      "etde-pose-eval: pose and straight-pipe fit (§4.1) on simulated straight pipe over a sweep "
      "of poses; a table for the along-ray residual, the canonical residual and PCL's RANSAC "
      "cylinder (diameter, pitch/yaw/roll, offsets, failures, time)."};
  etde::Options options;
  const auto config = etde::io::AddConfigOptions(app);
  app.add_option("--sequences", options.sequences, "straight-pipe sequences (each a new pose)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--frames", options.frames, "frames per sequence (warm-started in sequence)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", options.seed, "sweep and noise seed");
  app.add_option("--source", options.source,
                 "frames from the simulator (sim) or the tests' closed-form ray cast")
      ->check(CLI::IsMember({"sim", "closed-form"}));
  app.add_option("--noise-scale", options.noise_scale, "multiplies the depth noise σ")
      ->check(CLI::Range(0.0, 100.0));
  app.add_flag("--no-pcl{false}", options.pcl, "skip the PCL RANSAC baseline (slow)");
  app.add_option("--pcl-skip", options.pcl_options.point_skip,
                 "PCL baseline: every N-th point of the pose band")
      ->check(CLI::Range(1, 1024));
  app.add_option("--pcl-neighbours", options.pcl_options.normal_neighbours,
                 "PCL baseline: k of the normal estimation")
      ->check(CLI::Range(3, 1000));
  app.add_option("--pcl-threshold", options.pcl_options.distance_threshold_m,
                 "PCL baseline: RANSAC inlier distance, m")
      ->check(CLI::Range(0.0001, 1.0));
  app.add_option("--pcl-normal-weight", options.pcl_options.normal_distance_weight,
                 "PCL baseline: weight of the normals' angular distance")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--pcl-iterations", options.pcl_options.max_iterations,
                 "PCL baseline: most RANSAC iterations")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--pcl-axis-angle", options.pcl_options.max_axis_angle_deg,
                 "PCL baseline: axis within this angle of camera X (0: unconstrained), deg")
      ->check(CLI::Range(0.0, 90.0));
  app.add_option("--bias-noise", options.bias_noise_scales,
                 "noise scales of the bias table printed after the main table")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_flag("--no-bias{false}", options.bias, "skip the bias table (one sweep per level)");
  app.add_flag("-q,--quiet", options.quiet, "no progress output");
  if (const auto code = etde::io::ParseCommandLine(app, argc, argv)) return *code;
  return etde::io::RunReportingErrors("etde-pose-eval", [&] {
    const etde::Params params = config->Load();
    try {
      return etde::Run(options, params);
    } catch (const std::invalid_argument& e) {
      throw etde::io::ConfigError(e.what());
    }
  });
}
