// What the app's panels read from and do to a running game: the controller's one-step
// prediction error, and replacing its learner (the Memory panel's Clear and Load) while the
// running learner parameters are kept.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "humanoid.h"
#include "sticky/core/error.h"
#include "sticky/game/session.h"

namespace sticky::game {
namespace {

const std::string kAssets = std::string(STICKY_SOURCE_DIR) + "/assets";

class ControllerData : public ::testing::Test {
 protected:
  ControllerData() : model_(sticky::testing::Humanoid()) {
    cfg_.scenario = scenarios::LoadScenario(kAssets + "/scenarios/circle.toml");
  }
  robot::RobotModel model_;
  SessionConfig cfg_;
};

// none before two learner steps; then on the taught circle the learner predicts its next
// sample far better than "the hand stays where it is" does
TEST_F(ControllerData, ThePredictionErrorScoresEachOneStepPrediction) {
  Session s(model_, cfg_);
  int learned = 0;
  double error_sum = 0, still_sum = 0;
  int scored = 0;
  Eigen::Vector3d last_hand = Eigen::Vector3d::Zero();
  bool has_last = false;
  while (s.Time() < 20.0) {
    const bool row = s.Step();
    const control::ControlStatus& st = s.Controller().Status();
    if (st.learned) {
      ++learned;
      if (learned == 1) {
        EXPECT_EQ(st.prediction_error, -1.0) << "nothing predicted yet";
      }
      if (learned >= 2) {
        ASSERT_GE(st.prediction_error, 0.0) << "at " << s.Time();
        ASSERT_TRUE(std::isfinite(st.prediction_error));
      }
    }
    if (row && s.Time() > 10.0) {
      // the second half: memory has the loop
      const Eigen::Vector3d hand = s.LastRow().hand;
      if (has_last) {
        error_sum += st.prediction_error;
        still_sum += (hand - last_hand).norm();
        ++scored;
      }
      last_hand = hand;
      has_last = true;
    }
  }
  ASSERT_GT(scored, 50);
  const double mean_error = error_sum / scored, mean_still = still_sum / scored;
  std::printf("one-step prediction error %.4f m, standing still %.4f m\n", mean_error, mean_still);
  EXPECT_LT(mean_error, 0.01);
  EXPECT_LT(mean_error, 0.5 * mean_still);
}

// (prototypes reach the memory after the learner's delay, 50 samples: 5 s)

// a fresh learner (Clear) empties the memory and keeps the running parameters, even when it
// was made with others; the game goes on
TEST_F(ControllerData, AFreshLearnerClearsTheMemoryAndKeepsTheRunningParameters) {
  Session s(model_, cfg_);
  while (s.Time() < 8.0) s.Step();
  control::Controller& c = s.Controller();
  learning::LearnerParams live = c.Learner().Params();
  live.gp = 0.125;  // a running edit (it does not shape the memory)
  c.Learner().SetParams(live);
  ASSERT_GT(c.Learner().Memory().Size(), 0u);
  learning::LearnerParams other = live;
  other.gp = 0.01;
  c.ReplaceLearner(learning::Learner(other));
  EXPECT_EQ(c.Learner().Memory().Size(), 0u);
  EXPECT_EQ(c.Learner().Params(), live);
  while (s.Time() < 15.0) s.Step();
  EXPECT_TRUE(s.Summarize().finite);
  EXPECT_GT(c.Learner().Memory().Size(), 0u) << "learning again";
}

// a learner whose memory is shaped otherwise is refused and nothing changes
TEST_F(ControllerData, ALearnerShapedOtherwiseIsRefused) {
  Session s(model_, cfg_);
  while (s.Time() < 3.0) s.Step();
  control::Controller& c = s.Controller();
  const std::string before = c.Learner().Serialize();
  learning::LearnerParams other = c.Learner().Params();
  other.voxel *= 2;
  EXPECT_THROW(c.ReplaceLearner(learning::Learner(other)), sticky::core::ParamError);
  EXPECT_EQ(c.Learner().Serialize(), before);
}

// a saved memory replaces the running one, which then has exactly the saved prototypes
TEST_F(ControllerData, ASavedLearnerReplacesTheRunningOne) {
  Session a(model_, cfg_);
  while (a.Time() < 8.0) a.Step();
  const learning::Learner saved = a.Controller().Learner();
  ASSERT_GT(saved.Memory().Size(), 0u);
  Session b(model_, cfg_);
  while (b.Time() < 1.0) b.Step();
  b.Controller().ReplaceLearner(saved);
  EXPECT_TRUE(b.Controller().Learner().Memory() == saved.Memory());
  while (b.Time() < 3.0) b.Step();
  EXPECT_TRUE(b.Summarize().finite);
}

}  // namespace
}  // namespace sticky::game
