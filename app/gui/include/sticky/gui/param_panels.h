// The Learner and Controller panels: every parameter of learning::LearnerParams and
// control::ControlParams, edited by name through their Set/Get API (ParamTable,
// ControlParamTable), applied to the running game at once where that can be done, else kept
// for the next reset; live figures; a freeze's limit and figures.
#pragma once

#include <map>
#include <string>

#include "sticky/control/params.h"
#include "sticky/game/session.h"
#include "sticky/gui/panels.h"
#include "sticky/learning/params.h"

namespace sticky::gui {

/// The outcome of editing one parameter.
struct ParamEdit {
  bool ok = false;           ///< the value was taken (by the game now, or for the next reset)
  bool needs_reset = false;  ///< it shapes the memory or the buffers: it applies at the reset
  std::string message;       ///< why a value was refused, or the note about the reset
};

/// NAME = VALUE for the learner: set on `pending` (the parameters the next reset uses) and,
/// when the running learner can take it, on the session's learner too. A bad value changes
/// nothing and says why.
ParamEdit EditLearnerParam(game::Session& session, learning::LearnerParams& pending,
                           const std::string& name, const std::string& value);
/// The same for the controller (all of its parameters apply at once).
ParamEdit EditControlParam(game::Session& session, control::ControlParams& pending,
                           const std::string& name, const std::string& value);

/// What the two panels keep between frames.
struct ParamPanelState {
  learning::LearnerParams learner;  ///< what the next reset uses
  control::ControlParams control;
  std::string learner_message, control_message;
  bool learner_needs_reset = false;
  // the text fields being typed in (name -> text), kept until Enter or leaving the field
  std::map<std::string, std::string> editing;
};

/// A parameter's value as the panels show it: a real to 6 significant digits (no float
/// noise: 0.08235, not 0.0823500007), anything else as it is.
std::string ShowValue(const std::string& kind, const std::string& text);
/// The words beside a parameter's field: its doc with the unit in brackets ("prediction
/// match bound M_p (m)"), an angle in degrees first ("[45 deg] prediction match bound
/// M_a (rad)").
std::string ParamLabel(const core::ParamInfo& info, const std::string& value);
/// Its tooltip: name, doc, kind and range.
std::string ParamTooltip(const core::ParamInfo& info);

/// The gains' sliders: logarithmic over [kGainMin, kGainMax] across kGainSliderPx, wide
/// enough that a short drag changes a gain finely
/// (Panels.TheGainsHaveOneFineLogarithmicSliderEachAndStepButtons), the buttons a kGainStep
/// factor.
inline constexpr double kGainMin = 1e-5, kGainMax = 0.1, kGainStep = 1.1;
inline constexpr float kGainSliderPx = 220;

void LearnerPanel(game::Session& session, ParamPanelState& state, PanelRequests& req);
void ControllerPanel(game::Session& session, ParamPanelState& state);

}  // namespace sticky::gui
