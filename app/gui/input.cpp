#include "input.h"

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
    default:
      return Action::kNone;
  }
}

const std::vector<int>& BoundKeys() {
  static const std::vector<int> keys = {
      GLFW_KEY_SPACE,       GLFW_KEY_N, GLFW_KEY_R, GLFW_KEY_EQUAL, GLFW_KEY_KP_ADD, GLFW_KEY_MINUS,
      GLFW_KEY_KP_SUBTRACT, GLFW_KEY_C, GLFW_KEY_1, GLFW_KEY_2,     GLFW_KEY_3,      GLFW_KEY_4};
  return keys;
}

std::vector<Action> KeyActions(const std::vector<int>& pressed_keys, bool imgui_wants_keyboard) {
  std::vector<Action> out;
  if (imgui_wants_keyboard) return out;
  for (int k : pressed_keys)
    if (const Action a = KeyAction(k); a != Action::kNone) out.push_back(a);
  return out;
}

std::string BindingsHelp() {
  return "Space        pause / resume\n"
         "N            one step (paused)\n"
         "R            reset the game\n"
         "+ / -        speed x2 / half\n"
         "1 2 3 4      front, side, top, three-quarter view\n"
         "C            reset the camera\n"
         "left drag    orbit (right drag too)\n"
         "middle drag  pan (or Shift + drag)\n"
         "wheel        zoom\n"
         "Keys do nothing while a panel's text field has the keyboard.\n";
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
  switch (DragFor(in)) {
    case Drag::kOrbit:
      // dragging right turns the scene right (the eye goes left), dragging down tilts it
      // toward the user (the eye goes up)
      camera_.Orbit(-in.dx * kOrbitRadPerPx, in.dy * kOrbitRadPerPx);
      break;
    case Drag::kPan:
      camera_.Pan(in.dx, in.dy, in.height_px);
      break;
    case Drag::kNone:
      break;
  }
  if (in.wheel != 0 && std::isfinite(in.wheel)) camera_.Zoom(std::pow(kZoomPerClick, in.wheel));
}

}  // namespace sticky::gui
