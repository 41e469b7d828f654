// A game without the program: the humanoid of ASSETS/robots, the partner of
// ASSETS/scenarios/circle.toml, 20 simulated seconds at 500 Hz; prints the contact kept and
// the mean force. Usage: game_example ASSETS (the repository's assets folder).
#include <cstdio>
#include <exception>
#include <string>

#include "sticky/game/session.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scenarios/scenario.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: game_example ASSETS\n");
    return 2;
  }
  const std::string assets = argv[1];
  try {
    const auto model = sticky::robot::RobotModel::Load(assets + "/robots/humanoid.urdf");
    sticky::game::SessionConfig config;
    config.scenario = sticky::scenarios::LoadScenario(assets + "/scenarios/circle.toml");
    sticky::game::Session session(model, config);
    int steps = 0, contact = 0;
    double force = 0;
    while (session.Time() < 20.0) {
      session.Step();
      ++steps;
      if (session.Contact().in_contact) {
        ++contact;
        force += session.Contact().normal_force;
      }
    }
    std::printf("20 s of circle: contact %.3f, mean force %.2f N\n",
                static_cast<double>(contact) / steps, contact ? force / contact : 0.0);
    return contact > steps * 9 / 10 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "game_example: %s\n", e.what());
    return 2;
  }
}
