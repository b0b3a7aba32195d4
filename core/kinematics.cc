#include "core/kinematics.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace stylecost {

double Shape::BoundingRadius() const {
  switch (type) {
    case Type::kSphere:
      return size[0];
    case Type::kCapsule:
      return size[0] + size[1];
    case Type::kCylinder:
      return std::hypot(size[0], size[1]);
    case Type::kBox:
      return size.norm();
    case Type::kConvex:
      return hull->radius;
  }
  return 0.0;
}

void ConvexHull::Finish(const std::string& what) {
  const int nv = static_cast<int>(vertices.size());
  if (nv < 4)
    throw InputError(what + ": a convex hull needs at least 4 vertices, got " + std::to_string(nv));
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : vertices) centroid += v / nv;
  radius = 0;
  for (const Eigen::Vector3d& v : vertices) radius = std::max(radius, v.norm());
  normals.clear();
  offsets.clear();
  for (size_t f = 0; f < faces.size(); ++f) {
    std::array<int, 3>& t = faces[f];
    for (int i : t)
      if (i < 0 || i >= nv)
        throw InputError(what + ": face " + std::to_string(f) + " names vertex " +
                         std::to_string(i) + " (the hull has " + std::to_string(nv) + ")");
    Eigen::Vector3d n = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    if (n.norm() < 1e-14) continue;  // a sliver: its plane is carried by its neighbours
    n.normalize();
    if (n.dot(vertices[t[0]] - centroid) < 0) {
      n = -n;
      std::swap(t[1], t[2]);
    }
    const double off = n.dot(vertices[t[0]]);
    for (int i = 0; i < nv; ++i)
      if (n.dot(vertices[i]) > off + 1e-6)
        throw InputError(what + ": vertex " + std::to_string(i) + " lies outside face " +
                         std::to_string(f) + " (the hull is not convex)");
    normals.push_back(n);
    offsets.push_back(off);
  }
  if (normals.size() < 4) throw InputError(what + ": a convex hull needs at least 4 faces");
  edges.clear();
  for (const auto& t : faces)
    for (int k = 0; k < 3; ++k) {
      const int i = std::min(t[k], t[(k + 1) % 3]), j = std::max(t[k], t[(k + 1) % 3]);
      edges.push_back({i, j});
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
}

double ConvexHull::PlaneDistance(const Eigen::Vector3d& p, Eigen::Vector3d* normal) const {
  double best = -1e300;
  for (size_t f = 0; f < normals.size(); ++f) {
    const double d = normals[f].dot(p) - offsets[f];
    if (d > best) {
      best = d;
      if (normal) *normal = normals[f];
    }
  }
  return best;
}

std::vector<int> RobotModel::JointsMoving(int b) const {
  std::vector<int> j;
  for (int c = b; c >= 0; c = bodies[c].parent)
    if (bodies[c].joint >= 0) j.insert(j.begin(), bodies[c].joint);
  return j;
}

bool RobotModel::WithinLimits(const Eigen::VectorXd& q, double tol) const {
  if (q.size() != dof()) return false;
  for (int j = 0; j < dof(); ++j)
    if (!(q[j] >= lower[j] - tol && q[j] <= upper[j] + tol)) return false;
  return true;
}

void RobotModel::CheckLimits(const Eigen::VectorXd& q, const std::string& what, double tol) const {
  if (q.size() != dof()) {
    std::ostringstream os;
    os << what << ": expected " << dof() << " joint values, got " << q.size();
    throw InputError(os.str());
  }
  for (int j = 0; j < dof(); ++j) {
    if (!std::isfinite(q[j]))
      throw InputError(what + ": joint " + joint_names[j] + " is not finite");
    if (q[j] < lower[j] - tol || q[j] > upper[j] + tol) {
      std::ostringstream os;
      os << what << ": joint " << joint_names[j] << " = " << q[j] << " rad is outside its range ["
         << lower[j] << ", " << upper[j] << "]";
      throw InputError(os.str());
    }
  }
}

void KinematicsData::Compute(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != model.dof()) {
    std::ostringstream os;
    os << "forward kinematics: expected " << model.dof() << " joint values, got " << q.size();
    throw std::invalid_argument(os.str());
  }
  const size_t nb = model.bodies.size();
  pose_.resize(nb);
  axis_w_.resize(model.dof());
  anchor_w_.resize(model.dof());
  for (size_t b = 0; b < nb; ++b) {
    const Body& body = model.bodies[b];
    Eigen::Isometry3d X =
        body.parent >= 0 ? pose_[body.parent] * body.pose_in_parent : body.pose_in_parent;
    if (body.joint >= 0) {
      // Rotation by q about the axis through `anchor` (body frame), as MuJoCo's hinge.
      const Eigen::AngleAxisd R(q[body.joint], body.axis);
      Eigen::Isometry3d J = Eigen::Isometry3d::Identity();
      J.linear() = R.toRotationMatrix();
      J.translation() = body.anchor - J.linear() * body.anchor;
      axis_w_[body.joint] = X.linear() * body.axis;
      anchor_w_[body.joint] = X * body.anchor;
      X = X * J;
    }
    pose_[b] = X;
  }
}

Eigen::Isometry3d KinematicsData::ShapePose(const RobotModel& model, const Shape& s) const {
  return s.body >= 0 ? pose_[s.body] * s.pose : s.pose;
}

Eigen::Isometry3d KinematicsData::EePose(const RobotModel& model) const {
  return pose_[model.ee_body] * model.ee_in_body;
}

void KinematicsData::PointJacobian(const RobotModel& model, int b, const Eigen::Vector3d& p,
                                   Eigen::Ref<Eigen::MatrixXd> J) const {
  J.setZero();
  for (int c = b; c >= 0; c = model.bodies[c].parent) {
    const int j = model.bodies[c].joint;
    if (j >= 0) J.col(j) = axis_w_[j].cross(p - anchor_w_[j]);
  }
}

void KinematicsData::AddPointHessian(const RobotModel& model, int b, const Eigen::Vector3d& p,
                                     const Eigen::Vector3d& n, double scale,
                                     Eigen::Ref<Eigen::MatrixXd> H) const {
  // Joints moving b, root first. For i before j on the chain:
  //   d^2 p / dq_i dq_j = a_i x (a_j x (p - o_j)).
  int js[64];
  int m = 0;
  for (int c = b; c >= 0 && m < 64; c = model.bodies[c].parent)
    if (model.bodies[c].joint >= 0) js[m++] = model.bodies[c].joint;
  for (int u = m - 1; u >= 0; --u) {  // i: from the root
    for (int v = u; v >= 0; --v) {    // j: i itself or further out
      const int i = js[u], j = js[v];
      const Eigen::Vector3d dj = axis_w_[j].cross(p - anchor_w_[j]);
      const double h = scale * n.dot(axis_w_[i].cross(dj));
      H(i, j) += h;
      if (i != j) H(j, i) += h;
    }
  }
}

void KinematicsData::RotationJacobian(const RobotModel& model, int b,
                                      Eigen::Ref<Eigen::MatrixXd> J) const {
  J.setZero();
  for (int c = b; c >= 0; c = model.bodies[c].parent) {
    const int j = model.bodies[c].joint;
    if (j >= 0) J.col(j) = axis_w_[j];
  }
}

}  // namespace stylecost
