#include "sticky/app/game_setup.h"

#include <utility>

#include "sticky/app/cli_common.h"
#include "sticky/control/controller.h"
#include "sticky/control/params.h"
#include "sticky/core/error.h"
#include "sticky/io/trajectory.h"
#include "sticky/learning/params.h"

namespace sticky::app {
namespace {

// one NAME=VALUE to the learner or the controller; `variant` first is the caller's job
void SetOne(const std::string& name, const std::string& value, learning::LearnerParams& lp,
            control::ControlParams& cp) {
  if (control::IsControlParam(name)) {
    cp.Set(name, value);
  } else {
    lp.Set(name, value);
  }
}

void ApplySets(const std::vector<std::pair<std::string, std::string>>& pairs,
               const std::vector<std::string>& where, learning::LearnerParams& lp,
               control::ControlParams& cp) {
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < pairs.size(); ++i) {
      const auto& [n, v] = pairs[i];
      if ((n == "variant") != (pass == 0)) continue;
      // the message says where the setting came from: a scenario's line, or --set
      try {
        SetOne(n, v, lp, cp);
      } catch (const core::ParamError& e) {
        throw core::ParamError(where[i] + e.what());
      }
    }
  }
}

}  // namespace

GameSetup PrepareGame(const GameOptions& opt) {
  const std::string assets = AssetsDir();
  GameSetup g;
  g.scenario =
      scenarios::LoadScenario(scenarios::ResolveScenario(opt.scenario, assets + "/scenarios"));
  const std::string urdf = opt.urdf.empty() ? assets + "/robots/humanoid.urdf" : opt.urdf;
  g.model = std::make_unique<robot::RobotModel>(robot::RobotModel::Load(urdf));

  // the parameters: the game's defaults, the scenario's [set], then --set
  game::SessionConfig& cfg = g.config;
  cfg.scenario = g.scenario;
  cfg.seed = opt.seed >= 0 ? static_cast<uint64_t>(opt.seed) : g.scenario.seed;
  cfg.partner_csv = opt.partner_csv;
  std::vector<std::string> where;
  for (size_t i = 0; i < g.scenario.set.size(); ++i)
    where.push_back(g.scenario.source + ":" +
                    std::to_string(i < g.scenario.set_lines.size() ? g.scenario.set_lines[i] : 0) +
                    ": ");
  ApplySets(g.scenario.set, where, cfg.learner, cfg.control);
  const auto pairs = SplitSets(opt.sets);
  ApplySets(pairs, std::vector<std::string>(pairs.size(), "--set: "), cfg.learner, cfg.control);
  cfg.learner.Validate();
  cfg.control.Validate();
  return g;
}

std::unique_ptr<game::Session> StartSession(const robot::RobotModel& model,
                                            const game::SessionConfig& config,
                                            const std::string& load_memory) {
  auto session = std::make_unique<game::Session>(model, config);
  if (!load_memory.empty()) {
    learning::Learner& learner = session->Controller().Learner();
    // the learner's own messages name the file; a parameter it refuses is told with it
    learner.Load(load_memory);
    try {
      learner.SetParams(config.learner);
    } catch (const core::ParamError& e) {
      throw core::ParamError(load_memory + ": " + e.what());
    }
  }
  return session;
}

std::string ScenarioList() {
  std::string names;
  for (const auto& n : scenarios::ScenarioNames(AssetsDir() + "/scenarios")) names += " " + n;
  return names.substr(names.empty() ? 0 : 1);
}

nlohmann::ordered_json SummaryJson(const game::Session& session, double wall) {
  const game::Summary s = session.Summarize();
  const game::SessionConfig& cfg = session.Config();
  nlohmann::ordered_json j;
  j["scenario"] = cfg.scenario.name;
  j["scenario_file"] = cfg.scenario.source;
  j["seed"] = cfg.seed;
  j["seconds"] = s.seconds;
  j["steps"] = s.steps;
  j["wall_seconds"] = wall;
  j["realtime_factor"] = wall > 0 ? s.seconds / wall : 0.0;
  j["contact_fraction"] = s.contact_fraction;
  j["force_mean_n"] = s.force_mean_n;
  j["force_rms_n"] = s.force_rms_n;
  j["force_max_n"] = s.force_max_n;
  j["knot_shifts"] = s.knot_shifts;
  j["freezes"] = s.freezes;
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const auto& e : s.freeze_events) {
    nlohmann::ordered_json ev;
    ev["t"] = e.t;
    ev["limit"] = std::string(control::LimitName(e.limit));
    ev["value"] = e.value;
    ev["threshold"] = e.threshold;
    if (!e.joint.empty()) ev["joint"] = e.joint;
    events.push_back(ev);
  }
  j["freeze_events"] = events;
  j["peak_joint_error_rad"] = s.peak_joint_error;
  j["peak_hand_error_m"] = s.peak_hand_error;
  j["peak_joint_speed_rad_s"] = s.peak_joint_speed;
  j["peak_hand_speed_m_s"] = s.peak_hand_speed;
  j["partner_lost"] = s.losses;
  j["prototypes"] = s.prototypes;
  j["matched_fraction"] = s.matched_fraction;
  j["finite"] = s.finite;
  j["memory_bytes"] = session.Controller().Learner().MemoryBytes();
  return j;
}

}  // namespace sticky::app
