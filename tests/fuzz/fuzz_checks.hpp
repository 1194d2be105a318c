#pragma once
// What every extrinsic reader must return when it does not throw: a finite rigid transform
// within the limits of a sensor extrinsic. Traps (a fuzzer finding) otherwise.
#include <Eigen/Geometry>

#include "liraco/geometry/extrinsic.hpp"

inline void check_extrinsic(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  if (!T.matrix().allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      R.determinant() < 0.0 || T.translation().cwiseAbs().maxCoeff() > liraco::kMaxExtrinsicTranslationM)
    __builtin_trap();
}
