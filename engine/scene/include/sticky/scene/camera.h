// The camera shared by the renderer, the headless frames and the app: an orbit camera about a
// target (yaw about W's y, pitch up from the horizontal), perspective or orthographic, with
// the preset views. Matrices follow OpenGL (right-handed eye space looking down -z, clip
// depth in [-1, 1]), column-major as Eigen stores them, so they upload as they are.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sticky::scene {

enum class ViewPreset {
  kFront,         ///< facing the robot: its left (+x) on the image's right
  kSide,          ///< from the robot's left (+x): forward (+z) to the image's left
  kTop,           ///< from above, forward (+z) up the image, the robot's left on the image's left
  kThreeQuarter,  ///< from the robot's left, a little in front and above: both players side by side
                  ///< (the default of the app and the frames)
};

/// "front", "side", "top", "three-quarter"; nullopt for anything else.
std::optional<ViewPreset> ParseView(std::string_view name);
std::string_view ViewName(ViewPreset v);

struct Camera {
  Eigen::Vector3d target{0.1, 0.25, 0.25};  ///< the orbit centre (W, m)
  double distance = 1.6;                    ///< m, from the eye to the target
  double yaw = 0.0;    ///< rad about W's y: 0 looks from the front (eye on +z of the target)
  double pitch = 0.0;  ///< rad, + from above; [-pi/2, pi/2]
  double fov_y = 0.7;  ///< rad, perspective
  bool orthographic = false;
  double ortho_height = 1.0;  ///< m shown top to bottom when orthographic
  double near_m = 0.02, far_m = 30.0;

  /// A preset looking at the game's place (the arm's workspace in front of the left shoulder).
  static Camera Preset(ViewPreset v);

  Eigen::Vector3d Eye() const;
  /// The image's up direction in W (well defined at pitch = +-pi/2 too).
  Eigen::Vector3d Up() const;
  /// W -> eye space.
  Eigen::Matrix4f View() const;
  /// Eye space -> clip space for a viewport of width / height = aspect.
  Eigen::Matrix4f Projection(double aspect) const;

  /// Turns the view about the target (rad); pitch is kept within [-pi/2, pi/2].
  void Orbit(double d_yaw, double d_pitch);
  /// Moves the target in the view plane by a drag of (dx, dy) pixels (x right, y down) in a
  /// viewport `height_px` high, so the scene follows the pointer at the target's depth.
  void Pan(double dx_px, double dy_px, int height_px);
  /// Scales the distance (orthographic: the height shown) by factor (< 1 zooms in), kept
  /// within camera.cpp's kMinDistance and kMaxDistance (m).
  void Zoom(double factor);

  /// p_W in pixels of a width x height image (origin top left, y down) and its window depth
  /// in [0, 1] (OpenGL's default depth range). False when the point is behind the eye.
  bool Project(const Eigen::Vector3d& p_W, int width, int height, Eigen::Vector3d* px) const;
  /// The ray through pixel (x, y) of a width x height image (Project's pixels): it starts on
  /// the near plane and runs along the unit `dir` into the scene. False for an empty image or
  /// a non-finite pixel.
  bool Ray(double x_px, double y_px, int width, int height, Eigen::Vector3d* origin,
           Eigen::Vector3d* dir) const;
};

}  // namespace sticky::scene
