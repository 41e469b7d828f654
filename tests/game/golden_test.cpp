// The golden run: 60 s of paper-session (seed 1, the defaults), its log rows, the robot's
// final joint state and the learner's memory file, each hashed (FNV-1a, 64 bits) and compared
// with the hashes committed here. Any change to what the game computes changes them: when
// that is meant, run the test, take the new hashes from its failure message, put them here
// and say so in the commit and in CHANGELOG.md.
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "humanoid.h"
#include "sticky/game/session.h"
#include "test_support.h"

namespace sticky::game {
namespace {

const std::string kAssets = std::string(STICKY_SOURCE_DIR) + "/assets";

// the hashes of the run as committed
constexpr uint64_t kLogHash = 0xe4d331ee12e26936;
constexpr uint64_t kJointsHash = 0x1ef7ebee55c505f6;
constexpr uint64_t kMemoryHash = 0x1f72787d14adbcec;

struct Fnv1a {
  uint64_t h = 14695981039346656037ull;
  void Add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  void Add(const std::string& s) { Add(s.data(), s.size()); }
};

std::string Hex(uint64_t h) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%016" PRIx64, h);
  return b;
}

TEST(Golden, SixtySecondsOfPaperSessionAreTheCommittedBytes) {
  const robot::RobotModel model = sticky::testing::Humanoid();
  SessionConfig config;
  config.scenario = scenarios::LoadScenario(kAssets + "/scenarios/paper-session.toml");
  Session s(model, config);
  Fnv1a log, joints, memory;
  log.Add(Session::CsvHeader());
  int rows = 0;
  while (s.Time() < 60.0 - 1e-9) {
    if (s.Step()) {
      log.Add(Session::CsvRow(s.LastRow()));
      ++rows;
    }
  }
  const Eigen::VectorXd q = s.World().JointPositions(), qd = s.World().JointVelocities();
  joints.Add(q.data(), sizeof(double) * static_cast<size_t>(q.size()));
  joints.Add(qd.data(), sizeof(double) * static_cast<size_t>(qd.size()));
  memory.Add(s.Controller().Learner().Serialize());
  EXPECT_EQ(rows, 600);
  const std::string now = "log " + Hex(log.h) + ", joints " + Hex(joints.h) + ", memory " +
                          Hex(memory.h) + " (" + std::to_string(rows) + " rows)";
  EXPECT_EQ(log.h, kLogHash) << now;
  EXPECT_EQ(joints.h, kJointsHash) << now;
  EXPECT_EQ(memory.h, kMemoryHash) << now;
}

}  // namespace
}  // namespace sticky::game
