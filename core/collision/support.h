// Support functions and separating axes of collision shapes (world frame, metres): the exact
// bounds the checker uses for convex hulls, apart or penetrating.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/kinematics.h"

namespace stylecost {

// h(n) = max over the whole shape (radius included) of n . x, world frame; *at (may be null)
// receives a point where it is attained.
double Support(const Shape& s, const Eigen::Isometry3d& X, const Eigen::Vector3d& n,
               Eigen::Vector3d* at);

// Separation of a from b along the unit direction n (pointing from b towards a): min over a of
// n . x minus max over b of n . x. The signed distance is the largest separation over all
// directions, so any one is a lower bound of it, apart or penetrating.
double Separation(const Shape& a, const Eigen::Isometry3d& Xa, const Shape& b,
                  const Eigen::Isometry3d& Xb, const Eigen::Vector3d& n);

// Directions for Separation: the centres' direction, the separating-axis candidates that the
// faces of a polytope give (a's outward face normals reversed, b's as they are; boxes have 6)
// and edge-edge crossings (both signs; left out when there are more than 4096 edge pairs).
std::vector<Eigen::Vector3d> SeparatingAxes(const Shape& a, const Eigen::Isometry3d& Xa,
                                            const Shape& b, const Eigen::Isometry3d& Xb);

// The largest Separation over the cheap directions only (the centres' and a box's 6 axes),
// without allocating: the checker's lower bound for hulls, on every evaluation.
double CheapSeparation(const Shape& a, const Eigen::Isometry3d& Xa, const Shape& b,
                       const Eigen::Isometry3d& Xb);

}  // namespace stylecost
