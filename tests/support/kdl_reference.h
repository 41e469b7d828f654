// An independent kinematics oracle for the tests: KDL chains and trees built straight from
// urdfdom's model of the same URDF (Debian has no kdl_parser, so this is the small builder).
// It shares no code with sticky_sim: urdfdom's poses go to KDL frames directly.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>

namespace sticky::testing {

inline KDL::Frame ToKdl(const urdf::Pose& p) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// the segment a URDF link makes with the joint above it (kdl_parser's convention: the joint
// sits at the joint origin, its axis expressed in the parent frame)
inline KDL::Segment ToSegment(const urdf::Link& link) {
  const urdf::Joint& j = *link.parent_joint;
  const KDL::Frame F_PJ = ToKdl(j.parent_to_joint_origin_transform);
  KDL::Joint joint(j.name, KDL::Joint::Fixed);
  if (j.type == urdf::Joint::REVOLUTE) {
    const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
    joint = KDL::Joint(j.name, F_PJ.p, F_PJ.M * (axis / axis.Norm()), KDL::Joint::RotAxis);
  } else if (j.type != urdf::Joint::FIXED) {
    throw std::runtime_error("kdl_reference: joint " + j.name + " is neither revolute nor fixed");
  }
  // mass and centre of mass only: the tests ask KDL for static torques
  KDL::RigidBodyInertia inertia;
  if (link.inertial) {
    const KDL::Frame F_LI = ToKdl(link.inertial->origin);
    inertia = KDL::RigidBodyInertia(link.inertial->mass, F_LI.p, KDL::RotationalInertia());
  }
  return KDL::Segment(link.name, joint, F_PJ, inertia);
}

/// The chain from the root to `tip`, and its movable joints' names, root first.
struct KdlChain {
  KDL::Chain chain;
  std::vector<std::string> joints;
};

inline KdlChain BuildKdlChain(const urdf::ModelInterface& model, const std::string& tip) {
  std::vector<urdf::LinkConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = model.getLink(tip); l && l->getParent(); l = l->getParent())
    path.push_back(l);
  std::reverse(path.begin(), path.end());
  KdlChain out;
  for (const auto& l : path) {
    out.chain.addSegment(ToSegment(*l));
    if (l->parent_joint->type == urdf::Joint::REVOLUTE) out.joints.push_back(l->parent_joint->name);
  }
  return out;
}

/// The whole tree (for inverse dynamics over every link).
inline KDL::Tree BuildKdlTree(const urdf::ModelInterface& model) {
  KDL::Tree tree(model.getRoot()->name);
  std::vector<urdf::LinkConstSharedPtr> todo{model.getRoot()};
  while (!todo.empty()) {
    const auto link = todo.back();
    todo.pop_back();
    for (const auto& c : link->child_links) {
      if (!tree.addSegment(ToSegment(*c), link->name))
        throw std::runtime_error("kdl_reference: cannot add " + c->name);
      todo.push_back(c);
    }
  }
  return tree;
}

inline Eigen::Isometry3d ToEigen(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()(r) = F.p(r);
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
  }
  return X;
}

}  // namespace sticky::testing
