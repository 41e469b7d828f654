// The window's keys and mouse as actions on the game and the camera. No window, no GL: the
// app fills a PointerInput and a list of pressed keys from ImGui's io each frame, so the
// bindings (and that nothing happens while ImGui wants the keyboard or the mouse) are tested
// without one.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sticky/scene/camera.h"

namespace sticky::gui {

enum class Action {
  kNone,
  kTogglePause,        ///< Space
  kStep,               ///< N: one learner period, Shift+N one physics step (pauses first)
  kReset,              ///< R: the session rebuilt from its configuration (asked first)
  kFaster,             ///< + (or =): speed x2
  kSlower,             ///< -: speed / 2
  kResetCamera,        ///< C: the current preset's view again
  kViewFront,          ///< 1
  kViewSide,           ///< 2
  kViewTop,            ///< 3
  kViewThreeQuarter,   ///< 4
  kTogglePartnerLead,  ///< L: the mouse's partner leads (held where it is) or follows
  kPartnerToScript,    ///< P: the scenario drives the partner again
  kSelectHand,         ///< G: select the partner's hand (a left drag anywhere leads it) or not
  kDeselect,           ///< Escape: no hand selected
  kResume,             ///< Enter: the robot out of its safety freeze
  kTogglePanels,       ///< Tab: hide or show every panel
  kFullScreen,         ///< F11: full screen or back
  kFollowContact,      ///< F: the camera follows the contact (frames both hands) or stays
};

/// The action a key (a GLFW key code) is bound to; kNone for unbound keys.
Action KeyAction(int glfw_key);
/// The camera preset a view action picks (1-4); nullopt for the other actions.
std::optional<scene::ViewPreset> ViewOf(Action a);
/// The keys' actions in order, none of them while ImGui wants the keyboard (a text field
/// has the focus) or while the pointer is not over the scene (over a panel, or out of the
/// window): typing meant for a field that did not take the focus must not fire a reset
/// (Input.KeysActOnlyOverTheSceneAndNotWhileImGuiHasTheKeyboard).
std::vector<Action> KeyActions(const std::vector<int>& pressed_keys, bool imgui_wants_keyboard,
                               bool pointer_over_scene);
/// The keys and mouse bindings, one per line (the Help panel).
std::string BindingsHelp();

/// The partner's hand taken with the mouse: a press on the hand grabs it; while held, the hand's
/// centre goes where the pointer's ray meets a plane through the hand facing the camera (the
/// grab's offset kept, so the hand does not jump to the pointer); Ctrl + wheel moves that
/// plane into the scene or back. No window, no GL: rays in, points out.
class HandGrab {
 public:
  /// m: the hand is picked within this much of its sphere
  static constexpr double kPickMargin = 0.015;
  /// px: a press this far outside the hand's disc on the screen takes it too, so a newcomer's
  /// near miss of the moving hand takes it rather than orbiting the camera
  /// (HandGrab.APressNearTheHandOrAnywhereOnceSelectedTakesIt)
  static constexpr double kPickPixels = 28;
  static constexpr double kDepthPerClick = 0.01;  ///< m per wheel click
  static constexpr double kMaxDepth = 0.15;       ///< m, the plane's offset either way at most
  /// m: the hand's target stays within this of where the grab began (a ray almost along the
  /// plane would throw it far)
  static constexpr double kMaxReach = 0.5;

  /// The distance along the unit ray (o, d) to the sphere (centre, radius + kPickMargin), or
  /// a negative number when it misses.
  static double Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    const Eigen::Vector3d& centre, double radius);
  /// Whether a press at pixel p takes the hand whose disc on the screen is (c, r) pixels:
  /// within r + kPickPixels of c, or anywhere while the hand is selected.
  static bool PressTakes(bool selected, const Eigen::Vector2d& p, const Eigen::Vector2d& c,
                         double r);
  /// Selected (G): a left drag anywhere in the scene leads the hand; not: only a press on or
  /// near it.
  void Select(bool on) { selected_ = on; }
  bool Selected() const { return selected_; }
  /// Takes the hand: the plane through `centre` with the normal `facing`, toward the camera's
  /// eye in the window, so the plane is the screen's in every view (the palm's plane, seen
  /// edge-on from the side, threw the hand far for a short drag:
  /// HandGrab.InEveryViewTheHandStaysUnderThePointer). False (and nothing taken) when the ray
  /// runs along the plane.
  bool Begin(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& centre,
             const Eigen::Vector3d& facing);
  /// Where the hand's centre goes for the pointer's ray now; false (keep the last) when the
  /// ray runs along the plane or away from it, or nothing is held.
  bool Target(const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d* centre) const;
  /// Wheel clicks with the modifier: + moves the plane away from the eye (into the scene),
  /// - toward it.
  void Nudge(double clicks);
  void End() { active_ = false; }
  bool Active() const { return active_; }
  /// m: how far the plane has been moved into the scene since the grab.
  double Depth() const { return depth_; }
  /// The plane's unit normal (toward the eye when it was taken).
  const Eigen::Vector3d& Normal() const { return normal_; }

 private:
  bool active_ = false, selected_ = false;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero(), normal_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();  // centre - the ray's hit on the plane
  double depth_ = 0;
};

/// The mouse over the scene for one frame.
struct PointerInput {
  bool imgui_wants_mouse = false;                    ///< the pointer is over (or dragging) a panel
  bool left = false, right = false, middle = false;  ///< buttons held
  bool shift = false;
  double dx = 0, dy = 0;  ///< pointer motion since the last frame (pixels, y down)
  double wheel = 0;       ///< wheel clicks, + away from the user
  int height_px = 720;    ///< the window's height (pans follow the pointer)
  /// The left drag belongs to something in the scene (a grabbed object), not the camera.
  bool left_taken = false;
};

enum class Drag { kNone, kOrbit, kPan };
/// The sphere (centre, radius) on a width x height image: its centre and radius in pixels;
/// false when it is behind the eye.
bool ScreenDisc(const scene::Camera& camera, const Eigen::Vector3d& centre, double radius,
                int width, int height, Eigen::Vector2d* c_px, double* r_px);

/// What a drag does: the left (on empty space) or the right button orbit, the middle button
/// or any button with Shift pans.
Drag DragFor(const PointerInput& in);

/// The window's camera: a preset to start from, turned by the mouse.
class CameraControl {
 public:
  static constexpr double kOrbitRadPerPx = 0.006;
  static constexpr double kZoomPerClick = 0.9;  ///< distance factor per wheel click away

  explicit CameraControl(scene::ViewPreset preset = scene::ViewPreset::kThreeQuarter);
  /// Orbits, pans and zooms by the frame's mouse; nothing while ImGui wants the mouse. A pan
  /// ends following (it moves the target away); the wheel while following scales the
  /// framing.
  void Apply(const PointerInput& in);
  /// Following the contact (F): each frame the target eases toward the middle of the two
  /// hands and the distance toward one where they and kFollowMargin around them fill
  /// kFollowFill of the height; the user's orbit is kept.
  void SetFollow(bool on);
  bool Following() const { return follow_; }
  void Follow(const Eigen::Vector3d& palm, const Eigen::Vector3d& hand, double dt);
  static constexpr double kFollowMargin = 0.12;  ///< m around the hands
  static constexpr double kFollowFill = 0.6;     ///< of the image's height
  static constexpr double kFollowTau = 0.4;      ///< s, how fast the camera eases
  /// The preset's view (and the preset Reset returns to).
  void SetView(scene::ViewPreset preset);
  void Reset() { SetView(preset_); }
  /// Eases the target and the distance (or the orthographic height) toward these, as
  /// following does over dt with the time constant tau (the tour's camera moves).
  void EaseTo(const Eigen::Vector3d& target, double size, double dt, double tau);
  scene::ViewPreset Preset() const { return preset_; }
  const scene::Camera& Camera() const { return camera_; }

 private:
  scene::ViewPreset preset_;
  scene::Camera camera_;
  bool follow_ = false;
  double follow_zoom_ = 1.0;  // the wheel's scale on the framing while following
};

}  // namespace sticky::gui
