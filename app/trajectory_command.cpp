#include "sticky/app/trajectory_command.h"

#include <iostream>

#include "sticky/app/cli_common.h"
#include "sticky/io/outputs.h"
#include "sticky/io/trajectory.h"
#include "sticky/scenarios/paths.h"

namespace sticky::app {

void AddTrajectoryCommand(CLI::App& app, TrajectoryOptions& opt) {
  auto* cmd =
      app.add_subcommand("trajectory", "Write a built-in synthetic hand path as CSV t,x,y,z");
  cmd->add_option("--name", opt.name, "torsion-loop, circle or wander")
      ->check(CLI::IsMember(scenarios::BuiltinNames()))
      ->capture_default_str();
  cmd->add_option("--seconds", opt.seconds, "duration")
      ->check(FiniteRange(0.1, 1e5))
      ->capture_default_str();
  cmd->add_option("--rate", opt.rate, "samples per second")
      ->check(FiniteRange(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--noise", opt.noise, "sensor noise, m (standard deviation per axis)")
      ->check(FiniteRange(0.0, 0.1))
      ->capture_default_str();
  cmd->add_option("--seed", opt.seed, "noise seed")->capture_default_str();
  cmd->add_option("--out", opt.out, "output CSV (default: standard output)");
}

int RunTrajectory(const TrajectoryOptions& opt) {
  const auto tr = scenarios::Builtin(opt.name, opt.seconds, opt.rate, opt.noise, opt.seed);
  const std::string csv = scenarios::ToCsv(tr);
  if (opt.out.empty()) {
    std::cout << csv;
  } else {
    io::WriteFileAtomic(opt.out, csv);
  }
  return 0;
}

}  // namespace sticky::app
