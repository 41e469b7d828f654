// Shared by the subcommands that run a game (`play`, `gui`): the scenario, the robot and the
// session's configuration from the command line, and a session started from them.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sticky/game/session.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scenarios/scenario.h"

namespace sticky::app {

/// What the command line says about the game to play.
struct GameOptions {
  std::string scenario;           ///< a name in assets/scenarios or a TOML file
  int64_t seed = -1;              ///< -1: the scenario's
  std::vector<std::string> sets;  ///< NAME=VALUE for the learner or the controller
  std::string partner_csv;
  std::string urdf;  ///< "": assets/robots/humanoid.urdf
};

/// The scenario, the robot (held at a fixed address: a Session refers to it) and the
/// configuration: the game's defaults, the scenario's [set], then --set, validated.
struct GameSetup {
  scenarios::Scenario scenario;
  std::unique_ptr<robot::RobotModel> model;
  game::SessionConfig config;
};

/// Throws a core::Error (one line naming the file or the option) for any bad input.
GameSetup PrepareGame(const GameOptions& opt);

/// A session of the configuration; with load_memory not empty, its learner starts from that
/// saved state (with the configuration's parameters). Throws a core::Error for bad input.
std::unique_ptr<game::Session> StartSession(const robot::RobotModel& model,
                                            const game::SessionConfig& config,
                                            const std::string& load_memory);

/// What a run of the session came to, as `play` prints it (summary.json): the scenario, the
/// seed, the simulated and wall time, the contact and force, freezes with their events,
/// peaks, losses, the memory; `wall_seconds` is the run's wall time.
nlohmann::ordered_json SummaryJson(const game::Session& session, double wall_seconds);

/// The scenario names of assets/scenarios, separated by spaces (for --help).
std::string ScenarioList();

}  // namespace sticky::app
