// The §4.1 pose fit, in three parts: the elliptic-cylinder model and its residuals
// (elliptic_cylinder.h), the closed-form start on a first frame (initial_cylinder.h) and the
// Levenberg–Marquardt fitter (cylinder_fitter.h). PoseEstimator (pose_estimator.h) runs them.
#pragma once

#include "etde/cylinder_fitter.h"
#include "etde/elliptic_cylinder.h"
#include "etde/initial_cylinder.h"
