// Private to engine/sim: conversions between Eigen and Bullet (double precision) vectors.
#pragma once

#include <LinearMath/btVector3.h>
#include <Eigen/Core>

namespace sticky::sim::detail {

inline btVector3 Bt(const Eigen::Vector3d& v) {
  return btVector3(v.x(), v.y(), v.z());
}
inline Eigen::Vector3d Eig(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

}  // namespace sticky::sim::detail
