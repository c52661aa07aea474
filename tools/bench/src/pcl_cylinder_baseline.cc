#include "etde/bench/pcl_cylinder_baseline.h"

#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>

#include "etde/point_skip.h"
#include "etde/pose_fit.h"

namespace etde::bench {

struct PclCylinderBaseline::Impl {
  Params params;
  PclCylinderOptions options;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::Normal>::Ptr normals{new pcl::PointCloud<pcl::Normal>};
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree{new pcl::search::KdTree<pcl::PointXYZ>};
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> normal_estimation;
  pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> segmentation;
};

PclCylinderBaseline::PclCylinderBaseline(const Params& params, const PclCylinderOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->params = params;
  impl_->options = options;
  impl_->normal_estimation.setSearchMethod(impl_->tree);
  impl_->normal_estimation.setKSearch(options.normal_neighbours);
  auto& seg = impl_->segmentation;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_CYLINDER);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setNormalDistanceWeight(options.normal_distance_weight);
  seg.setMaxIterations(options.max_iterations);
  seg.setDistanceThreshold(options.distance_threshold_m);
  seg.setRadiusLimits(0.5 * params.pose.min_diameter_m, 0.5 * params.pose.max_diameter_m);
  if (options.max_axis_angle_deg > 0.0) {
    seg.setAxis(Eigen::Vector3f::UnitX());
    seg.setEpsAngle(static_cast<float>(DegToRad(options.max_axis_angle_deg)));
  }
}

PclCylinderBaseline::~PclCylinderBaseline() = default;

PoseResult PclCylinderBaseline::Estimate(const Frame& frame) {
  Impl& s = *impl_;
  PoseResult result;
  s.cloud->clear();
  const float lo = static_cast<float>(s.params.bands.pose_near_m);
  const float hi = static_cast<float>(s.params.bands.pose_far_m);
  // The core's skipping pattern (§5, point_skip.h), so both methods see the same points.
  ForEachSkippedPoint(frame, s.options.point_skip, [&](const PointXYZI& p) {
    if (p.valid() && p.x >= lo && p.x < hi) s.cloud->push_back({p.x, p.y, p.z});
  });
  result.num_sampled = static_cast<int>(s.cloud->size());
  if (s.cloud->size() < static_cast<std::size_t>(std::max(s.options.normal_neighbours, 20))) {
    result.status = PoseStatus::kTooFewPoints;
    return result;
  }
  s.normal_estimation.setInputCloud(s.cloud);
  s.normal_estimation.compute(*s.normals);
  s.segmentation.setInputCloud(s.cloud);
  s.segmentation.setInputNormals(s.normals);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  s.segmentation.segment(inliers, coefficients);
  result.num_inliers = static_cast<int>(inliers.indices.size());
  if (coefficients.values.size() != 7 || inliers.indices.empty()) {
    result.status = PoseStatus::kNoConvergence;
    return result;
  }
  const auto& c = coefficients.values;
  const Eigen::Vector3d point(c[0], c[1], c[2]);
  const Eigen::Vector3d direction(c[3], c[4], c[5]);
  const double radius = c[6];
  const Eigen::Vector3d gravity = frame.meta.gravity;
  const EllipticCylinder geometric = CylinderFromAxis(point, direction, radius, gravity);
  EllipticCylinder scs;
  if (!(gravity.allFinite() &&
        AlignRollTo(geometric, gravity, std::sin(s.params.pose.min_gravity_angle), scs))) {
    result.status = PoseStatus::kNoGravity;
    return result;
  }
  result.status = PoseStatus::kOk;
  result.pose = PoseFromCylinder(scs);
  return result;
}

}  // namespace etde::bench
