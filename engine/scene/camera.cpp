#include "sticky/scene/camera.h"

#include <algorithm>
#include <cmath>

namespace sticky::scene {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;
constexpr double kMinDistance = 0.05, kMaxDistance = 20.0;

}  // namespace

std::optional<ViewPreset> ParseView(std::string_view name) {
  if (name == "front") return ViewPreset::kFront;
  if (name == "side") return ViewPreset::kSide;
  if (name == "top") return ViewPreset::kTop;
  if (name == "three-quarter") return ViewPreset::kThreeQuarter;
  return std::nullopt;
}

std::string_view ViewName(ViewPreset v) {
  switch (v) {
    case ViewPreset::kFront:
      return "front";
    case ViewPreset::kSide:
      return "side";
    case ViewPreset::kTop:
      return "top";
    case ViewPreset::kThreeQuarter:
      return "three-quarter";
  }
  return "?";
}

Camera Camera::Preset(ViewPreset v) {
  Camera c;
  switch (v) {
    case ViewPreset::kFront:
      break;
    case ViewPreset::kSide:
      c.yaw = kHalfPi;
      break;
    case ViewPreset::kTop:
      c.yaw = 2.0 * kHalfPi;
      c.pitch = kHalfPi;
      c.target.y() = 0.2;
      break;
    case ViewPreset::kThreeQuarter:
      // from the robot's left and a little in front: the robot, the partner and the hands
      // between them side by side, neither body hiding the other
      c.yaw = 1.05;
      c.pitch = 0.32;
      c.target = Eigen::Vector3d(0.12, 0.28, 0.42);
      c.distance = 2.0;
      break;
  }
  return c;
}

Eigen::Vector3d Camera::Eye() const {
  const Eigen::Vector3d back(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                             std::cos(pitch) * std::cos(yaw));
  return target + distance * back;
}

Eigen::Vector3d Camera::Up() const {
  // the derivative of the eye direction along pitch: perpendicular to it at every pitch
  return Eigen::Vector3d(-std::sin(pitch) * std::sin(yaw), std::cos(pitch),
                         -std::sin(pitch) * std::cos(yaw));
}

Eigen::Matrix4f Camera::View() const {
  const Eigen::Vector3d eye = Eye();
  const Eigen::Vector3d back = (eye - target).normalized();  // eye space +z
  const Eigen::Vector3d up = Up().normalized();
  const Eigen::Vector3d right = up.cross(back);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.block<1, 3>(0, 0) = right.transpose();
  V.block<1, 3>(1, 0) = up.transpose();
  V.block<1, 3>(2, 0) = back.transpose();
  V(0, 3) = -right.dot(eye);
  V(1, 3) = -up.dot(eye);
  V(2, 3) = -back.dot(eye);
  return V.cast<float>();
}

Eigen::Matrix4f Camera::Projection(double aspect) const {
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  const double n = near_m, f = far_m;
  if (orthographic) {
    const double h = 0.5 * ortho_height, w = h * aspect;
    P(0, 0) = 1.0 / w;
    P(1, 1) = 1.0 / h;
    P(2, 2) = -2.0 / (f - n);
    P(2, 3) = -(f + n) / (f - n);
    P(3, 3) = 1.0;
  } else {
    const double t = 1.0 / std::tan(0.5 * fov_y);
    P(0, 0) = t / aspect;
    P(1, 1) = t;
    P(2, 2) = -(f + n) / (f - n);
    P(2, 3) = -2.0 * f * n / (f - n);
    P(3, 2) = -1.0;
  }
  return P.cast<float>();
}

void Camera::Orbit(double d_yaw, double d_pitch) {
  yaw = std::remainder(yaw + d_yaw, 4.0 * kHalfPi);
  pitch = std::clamp(pitch + d_pitch, -kHalfPi, kHalfPi);
}

void Camera::Pan(double dx_px, double dy_px, int height_px) {
  if (height_px <= 0) return;
  // metres per pixel at the target's depth
  const double span = orthographic ? ortho_height : 2.0 * distance * std::tan(0.5 * fov_y);
  const double m = span / height_px;
  const Eigen::Vector3d back = (Eye() - target).normalized();
  const Eigen::Vector3d up = Up().normalized();
  const Eigen::Vector3d right = up.cross(back);
  // dragging right moves the scene right: the target goes left
  target += m * (-dx_px * right + dy_px * up);
}

void Camera::Zoom(double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor)) return;
  if (orthographic)
    ortho_height = std::clamp(ortho_height * factor, kMinDistance, kMaxDistance);
  else
    distance = std::clamp(distance * factor, kMinDistance, kMaxDistance);
}

bool Camera::Project(const Eigen::Vector3d& p_W, int width, int height, Eigen::Vector3d* px) const {
  if (width <= 0 || height <= 0) return false;
  const Eigen::Vector4d e = View().cast<double>() * p_W.homogeneous();
  if (!orthographic && e.z() >= 0.0) return false;
  const Eigen::Vector4d c = Projection(static_cast<double>(width) / height).cast<double>() * e;
  const Eigen::Vector3d ndc = c.head<3>() / c.w();
  px->x() = 0.5 * (ndc.x() + 1.0) * width;
  px->y() = 0.5 * (1.0 - ndc.y()) * height;
  px->z() = 0.5 * (ndc.z() + 1.0);
  return true;
}

bool Camera::Ray(double x_px, double y_px, int width, int height, Eigen::Vector3d* origin,
                 Eigen::Vector3d* dir) const {
  if (width <= 0 || height <= 0 || !std::isfinite(x_px) || !std::isfinite(y_px)) return false;
  // the pixel's points on the near and far planes, back through the projection and the view
  const Eigen::Matrix4d inv =
      (Projection(static_cast<double>(width) / height).cast<double>() * View().cast<double>())
          .inverse();
  const double nx = 2.0 * x_px / width - 1.0, ny = 1.0 - 2.0 * y_px / height;
  const Eigen::Vector4d a = inv * Eigen::Vector4d(nx, ny, -1.0, 1.0);
  const Eigen::Vector4d b = inv * Eigen::Vector4d(nx, ny, 1.0, 1.0);
  const Eigen::Vector3d pa = a.head<3>() / a.w(), pb = b.head<3>() / b.w();
  const Eigen::Vector3d d = pb - pa;
  if (!pa.allFinite() || !(d.norm() > 0)) return false;
  *origin = pa;
  *dir = d.normalized();
  return true;
}

}  // namespace sticky::scene
