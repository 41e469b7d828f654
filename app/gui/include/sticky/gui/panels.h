// The window's ImGui panels. Each draws itself from what it is given and says what the user
// asked for; the app carries the requests out after the frame's panels. Needs an ImGui
// context (a window's, or one with no backend in the tests), no GL.
#pragma once

#include <cstdint>
#include <string>

#include <imgui.h>

#include "sticky/game/session.h"
#include "sticky/gui/demo.h"
#include "sticky/gui/input.h"
#include "sticky/gui/sim_clock.h"
#include "sticky/scene/scene.h"

namespace sticky::gui {

/// What the panels show that they do not own.
struct FrameStats {
  double fps = 0;        ///< drawn frames per second (smoothed)
  double frame_ms = 0;   ///< wall time per frame (smoothed)
  double sim_ratio = 0;  ///< simulated seconds per wall second (smoothed)
};

/// The requests of one frame's panels.
struct PanelRequests {
  bool reset = false;              ///< rebuild the session (with `seed`); asks first (ResetDialog)
  bool reset_confirmed = false;    ///< the dialog said yes (or there was nothing to lose)
  bool reset_keep_memory = false;  ///< the new session starts from the old one's memory
  bool resume = false;             ///< leave the robot's freeze
  bool view_changed = false;
  scene::ViewPreset view = scene::ViewPreset::kThreeQuarter;
  bool reset_camera = false;
  bool toggle_follow = false;  ///< the camera follows the contact, or stops
  // the Record panel's (data_panels.h), carried out once the frame is drawn
  std::string screenshot;     ///< write the window's picture to this PNG ("": none)
  bool frames_start = false;  ///< start writing frames (RecordPanelState says where)
  bool frames_stop = false;   ///< stop and move them into place
  bool demo_next = false, demo_previous = false;  ///< the demo's stage buttons
};

/// The settings the panels edit and keep between frames.
struct PanelState {
  int64_t seed = 1;     ///< the seed the next reset uses
  bool hidden = false;  ///< Tab: every panel hidden (the scene's sign and banner stay)
  scene::SceneOptions view;
  bool show_help = false;
  // the Partner panel's settings, applied again to a reset's new session
  bool own_push = false;  ///< the push below, not the scenario's
  float push_n = 4.0f;    ///< N
  float scenario_speed = 1.0f;
};

/// The simulation panel: time, speed, pause, single step, reset with the seed field.
/// The steps of one learner period (what Step takes; Shift+Step takes one).
int LearnerPeriodSteps(const game::Session& session, const SimClock& clock);

void SimulationPanel(const game::Session& session, SimClock& clock, const FrameStats& stats,
                     PanelState& state, PanelRequests& req);
/// The camera's presets and reset, and the View switches (SceneOptions).
void ViewPanel(const CameraControl& camera, PanelState& state, PanelRequests& req);
/// The partner: who moves its hand (the scenario, or the mouse leading or following), the
/// scenario's speed and the push, applied to the session at once; what it does now and the
/// contact force.
void PartnerPanel(game::Session& session, const HandGrab& grab, PanelState& state);
/// The Partner panel's ranges: the scenario's speed from kMinScenarioSpeed to the session's
/// largest, the push up to kMaxPanelPush (N).
inline constexpr double kMinScenarioSpeed = 0.25, kMaxPanelPush = 15.0;
/// The Partner panel's push and speed applied to a (new) session.
void ApplyPartnerSettings(const PanelState& state, game::Session& session);
/// The keys and mouse bindings (shown when state.show_help).
void HelpPanel(PanelState& state);

/// The demo's caption: the stage (number, title), what is happening now at the session's
/// time t and what to look at, the stage's progress, Previous and Next.
void CaptionPanel(const DemoTour& tour, double t, PanelRequests& req);

/// Call inside a panel (after Begin): moves it back within the display when it grew past an
/// edge (a collapsed panel at the bottom opened below the window, its buttons unreachable).
void KeepOnScreen();

/// Call after NewFrame when the display changed size (full screen, a resized window): each
/// panel that touched the display's right or bottom edge, and lies on that side of its
/// middle, moves with that edge, so a layout keeps its shape at any size.
void FollowDisplayEdges(ImVec2 before, ImVec2 after);
/// The same for the panels an ini kept at another display size, before they are made (their
/// kept positions: ImGui would first pull a panel left past the edge back inside).
void FollowKeptLayout(ImVec2 before, ImVec2 after);

/// Who moves the pair now, for the sign on the scene: frozen or lost as the robot is, else
/// what the partner does (the script's segment, or the mouse leading or following).
enum class Lead { kPartner, kRobot, kLost, kFrozen };
Lead WhoLeads(const game::Session& session);
/// The sign's words: "PARTNER LEADS" ("YOU LEAD" when the mouse has the partner),
/// "ROBOT LEADS", "LOST: ...", "FROZEN".
std::string LeadWords(Lead lead, bool user_partner);
/// The sign at the top middle of the scene, large (panels cover it).
void LeadSign(const game::Session& session);
/// A freeze's banner above every panel: what stopped in plain words, Resume (Enter).
void FreezeBanner(const game::Session& session, PanelRequests& req);
/// Turns a reset request into a question when the robot has learnt something: Reset keeping
/// what it learnt, Reset and forget, or Cancel. Call every frame; `prototypes` is the
/// memory's size.
void ResetDialog(size_t prototypes, PanelRequests& req);

/// Sets the speed from a slider's position in [0, 1] (logarithmic over SimClock's kMinSpeed
/// to kMaxSpeed) and back.
double SpeedFromSlider(double u);
double SliderFromSpeed(double speed);

}  // namespace sticky::gui
