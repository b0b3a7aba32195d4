// Closed-form distances from a segment (an arm capsule's core) to segments, boxes and
// cylinders: what CollisionChecker measures these pairs with instead of FCL's GJK.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/kinematics.h"

namespace stylecost {

// The core of a capsule (its axis segment p0 + t d, t in [0, 1]) or a sphere (d = 0) at pose X.
void CoreSegment(const Shape& s, const Eigen::Isometry3d& X, Eigen::Vector3d* p0,
                 Eigen::Vector3d* d);
// Nearest point of the solid cylinder of radius R and half-height H about the z axis to p.
Eigen::Vector3d CylinderNearest(const Eigen::Vector3d& p, double R, double H);
// Distance between the segments p0 + s d0 and p1 + t d1 (s, t in [0, 1]); d = 0 is a point.
// SegmentSegmentClosest also gives the parameters of a closest pair (either may be null).
double SegmentSegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& d0,
                              const Eigen::Vector3d& p1, const Eigen::Vector3d& d1);
double SegmentSegmentClosest(const Eigen::Vector3d& p0, const Eigen::Vector3d& d0,
                             const Eigen::Vector3d& p1, const Eigen::Vector3d& d1, double* s,
                             double* t);
// Distance from the segment a + t d (t in [0, 1]) to the box [-h, h] (same frame); 0 inside.
// *t_min (may be null) receives a t where it is attained.
double SegmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& d,
                          const Eigen::Vector3d& h, double* t_min = nullptr);
// Distance from the segment a + t d (t in [0, 1]) to the solid cylinder of radius R and
// half-height H about the z axis (same frame); 0 where it enters. *t_min as above.
double SegmentCylinderDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& d, double R,
                               double H, double* t_min = nullptr);

}  // namespace stylecost
