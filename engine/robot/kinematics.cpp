#include "sticky/robot/kinematics.h"

#include <cassert>

namespace sticky::robot {

Kinematics::Kinematics(const RobotModel& model, double min_inertia)
    : model_(model),
      subtree_mass_(static_cast<size_t>(model.NumLinks())),
      first_moment_(static_cast<size_t>(model.NumLinks())) {
  // the subtree masses, leaves first (parents come first in the model's order)
  const auto& links = model_.Links();
  for (size_t i = 0; i < links.size(); ++i) subtree_mass_[i] = links[i].mass;
  for (size_t i = links.size(); i-- > 1;)
    subtree_mass_[static_cast<size_t>(links[i].parent)] += subtree_mass_[i];
  inertia_L_.reserve(links.size());
  for (const Link& l : links) {
    Eigen::Matrix3d R;
    Eigen::Vector3d I;
    PrincipalInertia(l, min_inertia, &R, &I);
    inertia_L_.push_back(R * I.asDiagonal() * R.transpose());
  }
  moves_.resize(static_cast<size_t>(model.NumDofs()) * links.size());
  for (int k = 0; k < model.NumDofs(); ++k)
    for (size_t i = 0; i < links.size(); ++i)
      moves_[static_cast<size_t>(k) * links.size() + i] =
          model.DofMovesLink(k, static_cast<int>(i));
}

void Kinematics::Forward(const Eigen::VectorXd& q, LinkFrames* X_WL) const {
  assert(q.size() == model_.NumDofs());
  const auto& links = model_.Links();
  X_WL->resize(links.size());
  (*X_WL)[0].setIdentity();
  // parents come first in the model's order
  for (size_t i = 1; i < links.size(); ++i) {
    const Link& l = links[i];
    Eigen::Isometry3d X_WJ = (*X_WL)[static_cast<size_t>(l.parent)] * l.X_PJ;
    if (l.dof >= 0) X_WJ.rotate(Eigen::AngleAxisd(q(l.dof), l.axis));
    (*X_WL)[i] = X_WJ;
  }
}

LinkFrames Kinematics::Forward(const Eigen::VectorXd& q) const {
  LinkFrames X_WL;
  Forward(q, &X_WL);
  return X_WL;
}

void Kinematics::PointJacobian(const LinkFrames& X_WL, int link, const Eigen::Vector3d& p_LP,
                               Jacobian* J) const {
  J->setZero(6, model_.NumDofs());
  const Eigen::Vector3d p_WP = X_WL[static_cast<size_t>(link)] * p_LP;
  // each joint on the way to the root: its axis and its origin (the child frame's origin)
  for (int i = link; i >= 0; i = model_.LinkAt(i).parent) {
    const Link& l = model_.LinkAt(i);
    if (l.dof < 0) continue;
    const Eigen::Isometry3d& X_WJ = X_WL[static_cast<size_t>(i)];
    const Eigen::Vector3d a_W = X_WJ.linear() * l.axis;
    J->col(l.dof).head<3>() = a_W.cross(p_WP - X_WJ.translation());
    J->col(l.dof).tail<3>() = a_W;
  }
}

Jacobian Kinematics::PointJacobian(const LinkFrames& X_WL, int link,
                                   const Eigen::Vector3d& p_LP) const {
  Jacobian J;
  PointJacobian(X_WL, link, p_LP, &J);
  return J;
}

Eigen::VectorXd Kinematics::GravityCompensation(const LinkFrames& X_WL,
                                                const Eigen::Vector3d& g_W) const {
  Eigen::VectorXd tau;
  GravityCompensation(X_WL, g_W, &tau);
  return tau;
}

void Kinematics::GravityCompensation(const LinkFrames& X_WL, const Eigen::Vector3d& g_W,
                                     Eigen::VectorXd* tau) const {
  const auto& links = model_.Links();
  const size_t n = links.size();
  // the first moment (sum m c_W) of each subtree, leaves first
  std::vector<Eigen::Vector3d>& mc = first_moment_;
  for (size_t i = 0; i < n; ++i) mc[i] = links[i].mass * (X_WL[i] * links[i].p_LCm);
  for (size_t i = n; i-- > 1;) mc[static_cast<size_t>(links[i].parent)] += mc[i];
  // joint k carries the subtree's weight: tau_k = a . ((sum m c - M o) x (-g))
  tau->setZero(model_.NumDofs());
  for (size_t i = 1; i < n; ++i) {
    if (links[i].dof < 0) continue;
    const Eigen::Vector3d a_W = X_WL[i].linear() * links[i].axis;
    const Eigen::Vector3d r = mc[i] - subtree_mass_[i] * X_WL[i].translation();
    (*tau)(links[i].dof) = a_W.dot(r.cross(-g_W));
  }
}

void Kinematics::MassMatrix(const LinkFrames& X_WL, const std::vector<int>& dofs,
                            Eigen::MatrixXd* M) const {
  const auto& links = model_.Links();
  const Eigen::Index n = static_cast<Eigen::Index>(dofs.size());
  M->setZero(n, n);
  jc_.resize(3, n);
  jw_.resize(3, n);
  for (size_t i = 1; i < links.size(); ++i) {
    const Link& li = links[i];
    if (!(li.mass > 0.0)) continue;
    const Eigen::Vector3d c_W = X_WL[i] * li.p_LCm;
    bool moved = false;
    for (Eigen::Index a = 0; a < n; ++a) {
      const int k = dofs[static_cast<size_t>(a)];
      if (!moves_[static_cast<size_t>(k) * links.size() + i]) {
        jc_.col(a).setZero();
        jw_.col(a).setZero();
        continue;
      }
      moved = true;
      const size_t j = static_cast<size_t>(model_.DofLinkIndex(k));
      const Eigen::Vector3d a_W = X_WL[j].linear() * links[j].axis;
      jc_.col(a) = a_W.cross(c_W - X_WL[j].translation());
      jw_.col(a) = a_W;
    }
    if (!moved) continue;
    const Eigen::Matrix3d& R = X_WL[i].linear();
    const Eigen::Matrix3d I_W = R * inertia_L_[i] * R.transpose();
    M->noalias() += li.mass * jc_.transpose() * jc_;
    M->noalias() += jw_.transpose() * I_W * jw_;
  }
}

}  // namespace sticky::robot
