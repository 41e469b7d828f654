// The Learner and Controller panels: every parameter of learning::LearnerParams and
// control::ControlParams, edited by name through their Set/Get API (ParamTable,
// ControlParamTable), applied to the running game at once where that can be done, else kept
// for the next reset; live figures; the frozen banner with Resume.
#pragma once

#include <map>
#include <string>

#include "panels.h"
#include "sticky/control/params.h"
#include "sticky/game/session.h"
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

void LearnerPanel(game::Session& session, ParamPanelState& state, PanelRequests& req);
void ControllerPanel(game::Session& session, ParamPanelState& state, PanelRequests& req);

}  // namespace sticky::gui
