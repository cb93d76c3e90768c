#pragma once
// The vector type every kernel speaks.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wetbed {
using Vec3 = Eigen::Vector3d;
}  // namespace wetbed
