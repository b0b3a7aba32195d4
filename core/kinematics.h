// Kinematic model of a serial or branched arm of hinge joints, and its forward kinematics.
// Built from a MuJoCo model by sim/ (core itself knows nothing of MuJoCo), so that costs,
// constraints and IK run without mjData and are safe to use from several threads.
// Units: metres, radians. All poses are in the world frame unless a name says otherwise.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

namespace stylecost {

// A convex polytope in its shape's frame (metres): MuJoCo's convex hull of a mesh geom.
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;  // triangles, counter-clockwise seen from outside
  // From Finish(): outward unit normal and offset of each face that is not a sliver
  // (n . x <= offset inside), and the largest vertex norm (a sphere about the frame's origin
  // enclosing the hull).
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  std::vector<std::array<int, 2>> edges;  // each undirected edge of the faces once
  double radius = 0;
  // Orients every face outward (about the vertices' centroid) and computes the fields above.
  // Throws InputError (naming `what`) for fewer than 4 vertices or faces, an index out of range
  // or a vertex outside a face's plane by more than 1e-6 m (not convex).
  void Finish(const std::string& what);
  // Signed distance from a point (shape frame) to the hull's boundary, exact inside (< 0) and
  // a lower bound outside: the largest face-plane distance. *normal: that face's normal.
  double PlaneDistance(const Eigen::Vector3d& p, Eigen::Vector3d* normal) const;
};

// A collision shape in MuJoCo's conventions: sphere size[0] = radius; capsule and cylinder size
// = (radius, half-length along local z); box size = half-extents; convex: `hull` (size holds
// the half-extents of a box about the shape frame's origin enclosing it).
struct Shape {
  enum class Type { kSphere, kCapsule, kCylinder, kBox, kConvex };
  std::string name;
  std::string body_name;  // the model body it belongs to ("world" for fixed scenery)
  Type type = Type::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::shared_ptr<const ConvexHull> hull;  // kConvex only
  int body = -1;                           // RobotModel body index, or -1 for a static shape
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // in the body frame (world if static)
  double BoundingRadius() const;  // radius of a sphere about pose.translation() enclosing it
  // The ball swept about the shape's core (a point or a segment) that the checker subtracts:
  // size[0] for spheres and capsules, 0 for shapes measured whole.
  double CoreRadius() const {
    return type == Type::kSphere || type == Type::kCapsule ? size[0] : 0.0;
  }
};

struct Body {
  std::string name;
  int parent = -1;  // index of the parent body, -1: `pose_in_parent` is in the world frame
  Eigen::Isometry3d pose_in_parent = Eigen::Isometry3d::Identity();  // at q = 0
  int joint = -1;  // index of its hinge joint, -1 for a body welded to its parent
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   // joint axis, body frame (unit)
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // a point on the axis, body frame
};

struct RobotModel {
  std::string name;          // the robot ("jaco7"), or the model's name for a scene with its arm
  std::vector<Body> bodies;  // parents before children
  std::vector<std::string> joint_names;
  Eigen::VectorXd lower, upper;  // joint limits (radians); +/- infinity when unlimited
  std::vector<Shape> shapes;     // collision shapes attached to bodies
  int ee_body = -1;              // body carrying the end-effector site
  Eigen::Isometry3d ee_in_body = Eigen::Isometry3d::Identity();  // z axis: pointing direction
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();       // world; radius/height reference
  Eigen::VectorXd home;  // a comfortable, collision-free configuration (IK seed)

  int dof() const { return static_cast<int>(joint_names.size()); }
  // Joints that move body b (its own and its ancestors'), ascending.
  std::vector<int> JointsMoving(int b) const;
  // Throws std::invalid_argument when q has the wrong size; InputError naming `what` when a
  // joint is outside its limits by more than `tol`.
  void CheckLimits(const Eigen::VectorXd& q, const std::string& what, double tol = 1e-9) const;
  bool WithinLimits(const Eigen::VectorXd& q, double tol = 1e-9) const;
};

// Forward kinematics results for one configuration. Reusable: Compute() does not allocate after
// the first call with a given model.
class KinematicsData {
 public:
  // Computes every body pose for configuration q (dim model.dof()).
  void Compute(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q);
  const Eigen::Isometry3d& body_pose(int b) const { return pose_[b]; }
  Eigen::Isometry3d ShapePose(const RobotModel& model, const Shape& s) const;
  Eigen::Isometry3d EePose(const RobotModel& model) const;
  // 3 x dof translational Jacobian of the world point p (rigidly attached to body b).
  // Columns of joints that do not move b are zero.
  void PointJacobian(const RobotModel& model, int b, const Eigen::Vector3d& p,
                     Eigen::Ref<Eigen::MatrixXd> J) const;
  // H(i, j) += scale * n . d^2 p / (dq_i dq_j) for the world point p rigidly attached to body b
  // (dof x dof; only the joints that move b contribute).
  void AddPointHessian(const RobotModel& model, int b, const Eigen::Vector3d& p,
                       const Eigen::Vector3d& n, double scale, Eigen::Ref<Eigen::MatrixXd> H) const;
  // 3 x dof rotational Jacobian of body b (angular velocity per joint velocity).
  void RotationJacobian(const RobotModel& model, int b, Eigen::Ref<Eigen::MatrixXd> J) const;

 private:
  std::vector<Eigen::Isometry3d> pose_;
  std::vector<Eigen::Vector3d> axis_w_, anchor_w_;
};

}  // namespace stylecost
