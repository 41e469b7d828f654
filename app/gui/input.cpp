#include "sticky/gui/input.h"

#include <algorithm>
#include <cmath>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace sticky::gui {

Action KeyAction(int key) {
  switch (key) {
    case GLFW_KEY_SPACE:
      return Action::kTogglePause;
    case GLFW_KEY_N:
      return Action::kStep;
    case GLFW_KEY_R:
      return Action::kReset;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
      return Action::kFaster;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
      return Action::kSlower;
    case GLFW_KEY_C:
      return Action::kResetCamera;
    case GLFW_KEY_1:
      return Action::kViewFront;
    case GLFW_KEY_2:
      return Action::kViewSide;
    case GLFW_KEY_3:
      return Action::kViewTop;
    case GLFW_KEY_4:
      return Action::kViewThreeQuarter;
    case GLFW_KEY_L:
      return Action::kTogglePartnerLead;
    case GLFW_KEY_P:
      return Action::kPartnerToScript;
    case GLFW_KEY_G:
      return Action::kSelectHand;
    case GLFW_KEY_ESCAPE:
      return Action::kDeselect;
    case GLFW_KEY_ENTER:
    case GLFW_KEY_KP_ENTER:
      return Action::kResume;
    case GLFW_KEY_TAB:
      return Action::kTogglePanels;
    case GLFW_KEY_F11:
      return Action::kFullScreen;
    case GLFW_KEY_F:
      return Action::kFollowContact;
    default:
      return Action::kNone;
  }
}

std::optional<scene::ViewPreset> ViewOf(Action a) {
  switch (a) {
    case Action::kViewFront:
      return scene::ViewPreset::kFront;
    case Action::kViewSide:
      return scene::ViewPreset::kSide;
    case Action::kViewTop:
      return scene::ViewPreset::kTop;
    case Action::kViewThreeQuarter:
      return scene::ViewPreset::kThreeQuarter;
    default:
      return std::nullopt;
  }
}

std::vector<Action> KeyActions(const std::vector<int>& pressed_keys, bool imgui_wants_keyboard,
                               bool pointer_over_scene) {
  std::vector<Action> out;
  if (imgui_wants_keyboard || !pointer_over_scene) return out;
  for (int k : pressed_keys)
    if (const Action a = KeyAction(k); a != Action::kNone) out.push_back(a);
  return out;
}

std::string BindingsHelp() {
  return "left drag on (or near) the partner's hand   take it: the hand follows the\n"
         "             pointer on a plane facing you; release: the partner follows\n"
         "G            select the hand: a left drag anywhere leads it (G or Esc: no more)\n"
         "Ctrl + wheel (holding the hand)  the plane into the scene / back\n"
         "L            the mouse's partner leads (held still) / follows\n"
         "P            the scenario plays the partner again\n"
         "Space        pause / resume\n"
         "N            one learner period, 0.1 s (paused); Shift+N one 2 ms step\n"
         "R            reset the game (asks first when the robot has learnt)\n"
         "Enter        resume the robot after a safety freeze\n"
         "Tab          hide / show the panels\n"
         "F11          full screen / window\n"
         "F            the camera follows the contact / stays\n"
         "+ / -        speed x2 / half\n"
         "1 2 3 4      front, side, top, three-quarter view\n"
         "C            reset the camera\n"
         "left drag    orbit, away from the hand (right drag too)\n"
         "middle drag  pan (or Shift + drag)\n"
         "wheel        zoom\n"
         "Keys act while the pointer is over the scene, not over a panel,\n"
         "and never while a panel's text field has the keyboard.\n";
}

Drag DragFor(const PointerInput& in) {
  const bool left = in.left && !in.left_taken;
  if (!left && !in.right && !in.middle) return Drag::kNone;
  if (in.middle || in.shift) return Drag::kPan;
  return Drag::kOrbit;
}

CameraControl::CameraControl(scene::ViewPreset preset)
    : preset_(preset), camera_(scene::Camera::Preset(preset)) {}

void CameraControl::SetView(scene::ViewPreset preset) {
  preset_ = preset;
  camera_ = scene::Camera::Preset(preset);
}

void CameraControl::Apply(const PointerInput& in) {
  if (in.imgui_wants_mouse) return;
  const bool wheel = in.wheel != 0 && std::isfinite(in.wheel);
  if (follow_ && wheel)
    follow_zoom_ = std::clamp(follow_zoom_ * std::pow(kZoomPerClick, in.wheel), 0.2, 5.0);
  switch (DragFor(in)) {
    case Drag::kOrbit:
      // dragging right turns the scene right (the eye goes left), dragging down tilts it
      // toward the user (the eye goes up)
      camera_.Orbit(-in.dx * kOrbitRadPerPx, in.dy * kOrbitRadPerPx);
      break;
    case Drag::kPan:
      if (in.dx != 0 || in.dy != 0) follow_ = false;
      camera_.Pan(in.dx, in.dy, in.height_px);
      break;
    case Drag::kNone:
      break;
  }
  if (wheel && !follow_) camera_.Zoom(std::pow(kZoomPerClick, in.wheel));
}

void CameraControl::SetFollow(bool on) {
  follow_ = on;
  follow_zoom_ = 1.0;
}

void CameraControl::EaseTo(const Eigen::Vector3d& target, double size, double dt, double tau) {
  if (!target.allFinite() || !std::isfinite(size) || !(size > 0) || !std::isfinite(dt)) return;
  const double a = tau > 0 ? 1.0 - std::exp(-std::max(dt, 0.0) / tau) : 1.0;
  camera_.target += a * (target - camera_.target);
  // size: the height shown at the target
  if (camera_.orthographic) {
    camera_.ortho_height += a * (size - camera_.ortho_height);
  } else {
    const double distance = 0.5 * size / std::tan(0.5 * camera_.fov_y);
    camera_.distance += a * (distance - camera_.distance);
  }
}

void CameraControl::Follow(const Eigen::Vector3d& palm, const Eigen::Vector3d& hand, double dt) {
  if (!follow_) return;
  const double span = (palm - hand).norm() + 2 * kFollowMargin;
  EaseTo(0.5 * (palm + hand), follow_zoom_ * span / kFollowFill, dt, kFollowTau);
}

bool ScreenDisc(const scene::Camera& camera, const Eigen::Vector3d& centre, double radius,
                int width, int height, Eigen::Vector2d* c_px, double* r_px) {
  Eigen::Vector3d c, rim;
  if (!camera.Project(centre, width, height, &c) ||
      !camera.Project(centre + radius * camera.Up(), width, height, &rim))
    return false;
  *c_px = c.head<2>();
  *r_px = (rim.head<2>() - c.head<2>()).norm();
  return std::isfinite(*r_px);
}

bool HandGrab::PressTakes(bool selected, const Eigen::Vector2d& p, const Eigen::Vector2d& c,
                          double r) {
  if (selected) return true;
  return p.allFinite() && c.allFinite() && (p - c).norm() <= r + kPickPixels;
}

double HandGrab::Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     const Eigen::Vector3d& centre, double radius) {
  const double r = radius + kPickMargin;
  const Eigen::Vector3d oc = o - centre;
  const double b = oc.dot(d), c = oc.squaredNorm() - r * r;
  const double disc = b * b - c;
  if (!(disc >= 0)) return -1.0;
  const double s = -b - std::sqrt(disc);
  if (s >= 0) return s;
  // the ray starts inside the sphere
  return c <= 0 ? 0.0 : -1.0;
}

namespace {
// where the ray meets the plane (p, n); false when it runs along it or away from it
bool OnPlane(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& p,
             const Eigen::Vector3d& n, Eigen::Vector3d* hit) {
  const double dn = d.dot(n);
  if (!(std::abs(dn) > 1e-6)) return false;
  const double s = (p - o).dot(n) / dn;
  if (!(s > 0) || !std::isfinite(s)) return false;
  *hit = o + s * d;
  return true;
}
}  // namespace

bool HandGrab::Begin(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     const Eigen::Vector3d& centre, const Eigen::Vector3d& facing) {
  if (!centre.allFinite() || !facing.allFinite() || !(facing.norm() > 0)) return false;
  const Eigen::Vector3d n = facing.normalized();
  Eigen::Vector3d hit;
  if (!OnPlane(o, d, centre, n, &hit)) return false;
  active_ = true;
  start_ = centre;
  normal_ = n;
  offset_ = centre - hit;
  depth_ = 0;
  return true;
}

bool HandGrab::Target(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                      Eigen::Vector3d* centre) const {
  if (!active_) return false;
  const Eigen::Vector3d p = start_ - depth_ * normal_;
  Eigen::Vector3d hit;
  if (!OnPlane(o, d, p, normal_, &hit)) return false;
  Eigen::Vector3d c = hit + offset_;
  // within reach of where the grab began, on the plane
  const Eigen::Vector3d along = c - p;
  if (along.norm() > kMaxReach) c = p + along * (kMaxReach / along.norm());
  *centre = c;
  return true;
}

void HandGrab::Nudge(double clicks) {
  if (!active_ || !std::isfinite(clicks)) return;
  depth_ = std::clamp(depth_ + clicks * kDepthPerClick, -kMaxDepth, kMaxDepth);
}

}  // namespace sticky::gui
