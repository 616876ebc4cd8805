#include "problems/urdf_chain.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>
#include <vector>

namespace tebench {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d rotationOf(const urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}
Vector3d vectorOf(const urdf::Vector3& v) { return Vector3d(v.x, v.y, v.z); }

// Inertia about the centre of mass, shifted to a point at offset d from it: + m (|d|^2 I - d d^T).
Matrix3d parallelAxis(double m, const Vector3d& d) {
  return m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
}

// Adds a rigid body (mass m2, centre c2, inertia I2 about c2, all in J) to body j.
void addBody(SerialJoint& j, double m2, const Vector3d& c2, const Matrix3d& I2) {
  const double m = j.mass + m2;
  if (m <= 0.0) {
    j.inertia += I2;
    return;
  }
  const Vector3d c = (j.mass * j.com + m2 * c2) / m;
  j.inertia += parallelAxis(j.mass, j.com - c) + I2 + parallelAxis(m2, c2 - c);
  j.com = c;
  j.mass = m;
}

}  // namespace

SerialChainSpec chainFromUrdf(const std::string& filename, const std::string& base, const std::string& tip) {
  const std::string where = "URDF file '" + filename + "'";
  if (!std::filesystem::exists(filename)) throw std::invalid_argument(where + ": no such file");
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(filename);
  if (!model) throw std::invalid_argument(where + ": not a valid URDF document (urdfdom could not parse it)");
  if (!model->getLink(base)) throw std::invalid_argument(where + ": base link '" + base + "' is not in the model");
  if (!model->getLink(tip)) throw std::invalid_argument(where + ": tip link '" + tip + "' is not in the model");

  // The joints from tip up to base.
  std::vector<urdf::JointConstSharedPtr> path;
  std::set<std::string> on_path;
  for (urdf::LinkConstSharedPtr l = model->getLink(tip); l->name != base;) {
    on_path.insert(l->name);
    if (!l->parent_joint)
      throw std::invalid_argument(where + ": tip link '" + tip + "' does not descend from base link '" + base + "'");
    path.push_back(l->parent_joint);
    l = model->getLink(l->parent_joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());
  if (path.empty()) throw std::invalid_argument(where + ": base and tip are the same link '" + base + "'");

  SerialChainSpec spec;
  Matrix3d carry_R = Matrix3d::Identity();  // fixed transform since the last moving joint
  Vector3d carry_p = Vector3d::Zero();
  // A branch hanging off a moving link must be massless and fixed, or the chain is not serial.
  auto checkBranch = [&](const urdf::JointConstSharedPtr& j, auto&& self) -> void {
    if (j->type != urdf::Joint::FIXED)
      throw std::invalid_argument(where + ": joint '" + j->name + "' branches off the chain from '" + base + "' to '" +
                                  tip + "' (not a serial chain)");
    const urdf::LinkConstSharedPtr c = model->getLink(j->child_link_name);
    if (c->inertial && c->inertial->mass != 0.0)
      throw std::invalid_argument(where + ": link '" + c->name + "' (mass " + std::to_string(c->inertial->mass) +
                                  ") branches off the chain from '" + base + "' to '" + tip + "' (not a serial chain)");
    for (const auto& cj : c->child_joints) self(cj, self);
  };
  for (const urdf::JointConstSharedPtr& j : path) {
    const Matrix3d R = rotationOf(j->parent_to_joint_origin_transform.rotation);
    const Vector3d p = vectorOf(j->parent_to_joint_origin_transform.position);
    // The child link's frame in the current body's frame.
    const Vector3d link_p = carry_p + carry_R * p;
    const Matrix3d link_R = carry_R * R;
    if (j->type == urdf::Joint::FIXED) {
      carry_p = link_p;
      carry_R = link_R;
    } else if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS ||
               j->type == urdf::Joint::PRISMATIC) {
      SerialJoint sj;
      sj.name = j->name;
      sj.type = j->type == urdf::Joint::PRISMATIC ? SerialJoint::Type::kPrismatic : SerialJoint::Type::kRevolute;
      sj.pre_R = link_R;
      sj.pre_p = link_p;
      const Vector3d axis = vectorOf(j->axis);
      if (!(axis.norm() > 0.0)) throw std::invalid_argument(where + ": joint '" + j->name + "' has a zero axis");
      sj.axis = axis.normalized();
      spec.joints.push_back(sj);
      carry_R.setIdentity();
      carry_p.setZero();
    } else {
      throw std::invalid_argument(where + ": joint '" + j->name +
                                  "' is neither revolute, continuous, prismatic nor fixed");
    }
    const urdf::LinkConstSharedPtr link = model->getLink(j->child_link_name);
    if (link->inertial) {
      const urdf::Inertial& in = *link->inertial;
      if (!(in.mass >= 0.0))
        throw std::invalid_argument(where + ": link '" + link->name + "' mass " + std::to_string(in.mass) +
                                    " must be non-negative");
      Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const double lmin = Eigen::SelfAdjointEigenSolver<Matrix3d>(I).eigenvalues().minCoeff();
      if (lmin < -1e-12 * std::max(1.0, I.norm()))
        throw std::invalid_argument(where + ": link '" + link->name +
                                    "' inertia is not positive semidefinite (smallest eigenvalue " +
                                    std::to_string(lmin) + ")");
      // Inertial frame -> link frame -> current body's joint frame.
      const Matrix3d Ri = rotationOf(in.origin.rotation);
      const Vector3d ci = vectorOf(in.origin.position);
      if (!spec.joints.empty()) {
        const Matrix3d Rb = carry_R * Ri;
        addBody(spec.joints.back(), in.mass, carry_p + carry_R * ci, Rb * I * Rb.transpose());
      }
    }
    if (!spec.joints.empty())
      for (const auto& cj : link->child_joints)
        if (!on_path.count(cj->child_link_name)) checkBranch(cj, checkBranch);
  }
  if (spec.joints.empty()) throw std::invalid_argument(where + ": no moving joint between '" + base + "' and '" + tip + "'");
  spec.tool_R = carry_R;
  spec.tool_p = carry_p;
  return spec;
}

}  // namespace tebench
