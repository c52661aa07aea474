// The closed-form start of the §4.1 fit on a first frame (or after the warm start failed):
// a robust circle per pose band, whose centres give the axis.
#pragma once

#include <Eigen/Core>

#include "etde/band_sampling.h"
#include "etde/elliptic_cylinder.h"

namespace etde {

// First-frame initialisation in closed form, no iteration: an algebraic (Kåsa) circle fit of each
// band's points in the camera Y-Z plane, refitted once without points farther than
// `outlier_threshold_m` from the first circle. The two centres give the axis, their mean radius
// the radius. False when a band has fewer than 3 usable points or a fit is degenerate.
bool InitialCylinder(const SampleSet& samples, const Eigen::Vector3d& down_camera,
                     double outlier_threshold_m, EllipticCylinder& out);

}  // namespace etde
