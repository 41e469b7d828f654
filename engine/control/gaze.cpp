#include "sticky/control/gaze.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace sticky::control {
namespace {

// the angle about unit axis a that turns f toward d, both projected on the plane normal to a
double AngleAbout(const Eigen::Vector3d& a, const Eigen::Vector3d& f, const Eigen::Vector3d& d) {
  const Eigen::Vector3d fp = f - f.dot(a) * a, dp = d - d.dot(a) * a;
  return std::atan2(fp.cross(dp).dot(a), fp.dot(dp));
}

PanTilt FindPair(const robot::RobotModel& m, const char* pan, const char* tilt) {
  PanTilt p;
  p.pan_dof = m.DofIndex(pan);
  p.tilt_dof = m.DofIndex(tilt);
  p.pan_link = m.DofLinkIndex(p.pan_dof);
  p.tilt_link = m.DofLinkIndex(p.tilt_dof);
  return p;
}

}  // namespace

Eigen::Vector2d PointAt(const robot::RobotModel& model, const robot::LinkFrames& X_WL,
                        const PanTilt& pair, const Eigen::Vector3d& p_W) {
  const robot::Link& pan = model.LinkAt(pair.pan_link);
  const robot::Link& tilt = model.LinkAt(pair.tilt_link);
  // the pan joint's frame before its rotation, and the direction from the tilt joint
  const Eigen::Isometry3d X_WJ = X_WL[static_cast<size_t>(pan.parent)] * pan.X_PJ;
  const Eigen::Vector3d d_J =
      X_WJ.linear().transpose() * (p_W - X_WL[static_cast<size_t>(pair.tilt_link)].translation());
  const Eigen::Vector3d f = Eigen::Vector3d::UnitZ();
  const double a_pan = AngleAbout(pan.axis, f, d_J);
  // into the tilt joint's frame, after the pan (links between pan and tilt are fixed here)
  const Eigen::Matrix3d R_JT =
      Eigen::AngleAxisd(a_pan, pan.axis).toRotationMatrix() * tilt.X_PJ.linear();
  const double a_tilt = AngleAbout(tilt.axis, f, R_JT.transpose() * d_J);
  return {a_pan, a_tilt};
}

Gaze::Gaze(const robot::RobotModel& model)
    : model_(model),
      neck_(FindPair(model, "neck_pan", "neck_tilt")),
      eyes_{FindPair(model, "l_eye_pan", "l_eye_tilt"),
            FindPair(model, "r_eye_pan", "r_eye_tilt")} {}

double Gaze::Clamp(int dof, double q) const {
  const robot::Link& l = model_.DofLink(dof);
  const double margin = std::min(0.02, 0.25 * (l.upper - l.lower));
  return std::clamp(q, l.lower + margin, l.upper - margin);
}

bool Gaze::IsGazeDof(int k) const {
  if (k == neck_.pan_dof || k == neck_.tilt_dof) return true;
  for (const auto& e : eyes_)
    if (k == e.pan_dof || k == e.tilt_dof) return true;
  return false;
}

void Gaze::Targets(const robot::LinkFrames& X_WL, const Eigen::Vector3d& p_W, double head_share,
                   Eigen::VectorXd* q_target) const {
  const Eigen::Vector2d head = PointAt(model_, X_WL, neck_, p_W);
  (*q_target)(neck_.pan_dof) = Clamp(neck_.pan_dof, head_share * head.x());
  (*q_target)(neck_.tilt_dof) = Clamp(neck_.tilt_dof, head_share * head.y());
  for (const auto& e : eyes_) {
    const Eigen::Vector2d a = PointAt(model_, X_WL, e, p_W);
    (*q_target)(e.pan_dof) = Clamp(e.pan_dof, a.x());
    (*q_target)(e.tilt_dof) = Clamp(e.tilt_dof, a.y());
  }
}

}  // namespace sticky::control
