#include "targets.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>

#include "sticky/core/error.h"
#include "sticky/io/trajectory.h"
#include "sticky/learning/learner.h"
#include "sticky/learning/params.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scenarios/scenario.h"

namespace sticky::fuzz {
namespace {

[[noreturn]] void Defect(const char* target, const std::string& what) {
  std::fprintf(stderr, "fuzz %s: %s\n", target, what.c_str());
  std::abort();
}

std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// runs body; the format's own error is a refusal, anything else a defect
template <class Refusal, class Body>
void Expect(const char* target, Body body) {
  try {
    body();
  } catch (const Refusal&) {
  } catch (const std::exception& e) {
    Defect(target, std::string("an unexpected exception: ") + e.what());
  } catch (...) {
    Defect(target, "an exception that is not a std::exception");
  }
}

}  // namespace

void Csv(const uint8_t* data, size_t size) {
  Expect<io::InputError>("csv", [&] {
    const io::Trajectory tr = io::ParseTrajectoryCsv(Text(data, size), "fuzz.csv");
    for (size_t i = 0; i < tr.size(); ++i)
      if (!std::isfinite(tr.t[i]) || !tr.p[i].allFinite() || (i > 0 && !(tr.t[i] > tr.t[i - 1])))
        Defect("csv", "an accepted row that is not finite or not increasing");
    const io::Trajectory r = io::Resample(tr, 10.0, "fuzz.csv");
    for (const auto& p : r.p)
      if (!p.allFinite()) Defect("csv", "a resampled point that is not finite");
  });
}

void Scenario(const uint8_t* data, size_t size) {
  Expect<scenarios::ScenarioError>("scenario", [&] {
    const scenarios::Scenario s = scenarios::ParseScenario(Text(data, size), "fuzz.toml");
    if (!(s.seconds > 0) || !std::isfinite(s.seconds)) Defect("scenario", "seconds not finite");
    for (const auto& seg : s.segments)
      if (!seg.CenterAt(seg.at).allFinite()) Defect("scenario", "a centre that is not finite");
  });
}

void Params(const uint8_t* data, size_t size) {
  Expect<core::Error>("params", [&] {
    const learning::LearnerParams p = learning::ParseParams(Text(data, size), "fuzz.toml");
    p.Validate();
  });
}

void Memory(const uint8_t* data, size_t size) {
  // the bytes as they are (the checksum refuses almost all), and with the checksum repaired
  // (the decoder's own checks then meet every mutation)
  Expect<core::Error>("memory",
                      [&] { (void)learning::Learner::Deserialize(Text(data, size), "fuzz.bin"); });
  Expect<core::Error>("memory", [&] {
    learning::Learner l = learning::Learner::Deserialize(
        learning::WithRepairedChecksum(Text(data, size)), "fuzz.bin");
    // a memory that loads must play on: a few samples in, finite predictions out
    for (int k = 0; k < 5; ++k) {
      const double t = 0.2 * k;
      l.Observe(learning::Vec3(0.1 * std::cos(t), 0.4 + 0.1 * std::sin(t), 0.6));
    }
    for (const auto& p : l.Predict(10))
      if (!p.p.allFinite()) Defect("memory", "a prediction that is not finite");
  });
}

void Urdf(const uint8_t* data, size_t size) {
  Expect<robot::RobotModelError>("urdf", [&] {
    const robot::RobotModel m = robot::RobotModel::Parse(Text(data, size), "fuzz.urdf");
    for (int i = 0; i < m.NumLinks(); ++i)
      if (!std::isfinite(m.LinkAt(i).mass)) Defect("urdf", "a mass that is not finite");
  });
}

const std::vector<Target>& Targets() {
  static const std::vector<Target> t = {
      {"csv", Csv}, {"scenario", Scenario}, {"params", Params}, {"memory", Memory}, {"urdf", Urdf}};
  return t;
}

}  // namespace sticky::fuzz
