// Closed-form scenes of pipe features for the EDE/TDE tests and the pipeline benchmark: a
// straight pipe followed by a torus elbow (and the following straight), and a tee (main pipe
// with the branch opening + branch cylinder). A scene is the union of tubes around centreline
// segments and arcs; an organized camera frame is ray-cast from inside it (the first wall hit of
// each pixel's ray), so occlusion and sampling are what a camera on the axis would see.
// Intensity is cos(incidence) / range² (docs/glossary.md: ToF amplitude). No noise: the expected
// estimates are the scene's parameters exactly. Independent of the simulator and of the pose
// estimator.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "etde/frame.h"
#include "etde/params.h"
#include "etde/pipe_pose.h"
#include "etde/work_items.h"

namespace etde::test {

class TubeScene {
 public:
  // A tube of radius `radius` around the segment a → b.
  void AddSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);
  // A tube of radius `radius` around the circular arc centred at `centre` with radius
  // `arc_radius`, starting at centre + arc_radius·start_dir and turning toward `tangent` by
  // `angle` (start_dir ⟂ tangent, both unit).
  void AddArc(const Eigen::Vector3d& centre, const Eigen::Vector3d& start_dir,
              const Eigen::Vector3d& tangent, double arc_radius, double angle, double radius);

  // min over tubes of (distance to the centreline − tube radius): negative inside; `normal`
  // (optional) is the outward wall normal of the nearest tube.
  double Distance(const Eigen::Vector3d& p, Eigen::Vector3d* normal = nullptr) const;
  // Range of the first wall hit of the ray o + t·d (unit d, o inside the first tube, which must
  // be a segment), NaN beyond max_range.
  double Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range,
              Eigen::Vector3d* normal) const;

 private:
  struct Tube {
    bool arc = false;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();   // segment start, or arc centre
    Eigen::Vector3d b = Eigen::Vector3d::Zero();   // segment end
    Eigen::Vector3d e1 = Eigen::Vector3d::Zero();  // arc start direction
    Eigen::Vector3d e2 = Eigen::Vector3d::Zero();  // arc tangent at the start
    double arc_radius = 0.0, angle = 0.0, radius = 0.0;
  };
  double TubeDistance(const Tube& t, const Eigen::Vector3d& p, Eigen::Vector3d* closest) const;
  std::vector<Tube> tubes_;
};

// A straight pipe along X_S up to S_E, a torus elbow toward θ_E, then the following straight.
struct ElbowGeometry {
  double pipe_radius = 0.2421;  // r_E
  double start_x = 1.3;         // x_SE = Δx_E (camera's projection on the axis at x = 0)
  double bend_radius = 0.762;   // R_E (1.5D of NPS 20)
  double bend_angle = 1.5707963267948966;  // Φ
  double theta = 0.0;                      // θ_E = atan2(z, y) of the bend direction
  double following_length = 20.0;
  double length() const { return bend_radius * bend_angle; }  // l_E
};
TubeScene MakeElbowScene(const ElbowGeometry& g);

// A straight main pipe with a branch of radius r_B toward θ_T whose axis crosses X_S at
// start_x + branch_radius (O_T = start_x, E_T = start_x + 2 r_B).
struct TeeGeometry {
  double main_radius = 0.2421;
  double branch_radius = 0.2421;  // r_B
  double start_x = 1.4;           // x of O_T = Δx_T
  double theta = 0.0;             // θ_T
  double branch_length = 4.0;
};
TubeScene MakeTeeScene(const TeeGeometry& g);

// Organized camera-frame frame of `scene` seen from the camera at `pose` (p_S = R p_C + t),
// pinhole rays through the pixel centres of `camera`; returns outside [min_range, max_range]
// are invalid (NaN). Intensity = cos(incidence) / range². Gaussian range noise of
// `range_sigma_m` (0: none) from `seed`.
void RenderScene(const TubeScene& scene, const CameraParams& camera, const PipePose& pose,
                 Frame& out, double range_sigma_m = 0.0, std::uint64_t seed = 1);

// The work items the partition would build, computed independently of it (and of the pose
// estimator) for a frame whose camera frame IS the SCS (identity pose, lens on the axis): the
// pixels of the N_p skip pattern (etde/point_skip.h) with x in the ETDE band; the tee item keeps
// the points with
// ρ > PipeSection::WallRadius(θ) + wall_margin_m.
void MakeWorkItems(const Frame& scs_frame, const PipeSection& pipe, const Params& params,
                   ElbowWorkItem& elbow, TeeWorkItem& tee);

// Circular section of radius r.
inline PipeSection CircularSection(double r) {
  return PipeSection{2.0 * r, 2.0 * r, 0.0};
}
// Camera on the axis, aligned with the SCS, for a circular pipe of radius r.
PipePose AxisPose(double r);

}  // namespace etde::test
