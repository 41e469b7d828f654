// SimClock: the steps each frame takes at various speeds, pause, single steps, the cap on a
// slow frame, and no drift over a minute of frames.
#include "sticky/gui/sim_clock.h"
#include "sticky/core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace {

using sticky::gui::SimClock;

constexpr double kDt = 0.002;

// frames of `frame_s` for `seconds`; the steps taken
uint64_t RunFrames(SimClock& c, double frame_s, double seconds) {
  uint64_t n = 0;
  const int frames = static_cast<int>(std::llround(seconds / frame_s));
  for (int i = 0; i < frames; ++i) n += static_cast<uint64_t>(c.Advance(frame_s));
  return n;
}

TEST(SimClock, StepsPerFrameFollowTheSpeed) {
  for (double speed : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0}) {
    SimClock c(kDt, 1000);
    c.SetSpeed(speed);
    // 10 ms frames: 5 steps at 1x, 1.25 on average at 0.25x, 40 at 8x
    const uint64_t n = RunFrames(c, 0.010, 1.0);
    EXPECT_EQ(n, static_cast<uint64_t>(std::llround(speed / kDt))) << "speed " << speed;
    EXPECT_NEAR(c.SimTime(), speed, 1e-9) << speed;
  }
  SimClock c(kDt);
  EXPECT_EQ(c.Advance(0.010), 5);
  c.SetSpeed(4);
  EXPECT_EQ(c.Advance(0.010), 20);
}

TEST(SimClock, SpeedIsClampedToItsRange) {
  SimClock c(kDt);
  c.SetSpeed(100);
  EXPECT_EQ(c.Speed(), SimClock::kMaxSpeed);
  c.SetSpeed(0.01);
  EXPECT_EQ(c.Speed(), SimClock::kMinSpeed);
  c.SetSpeed(std::nan(""));
  EXPECT_EQ(c.Speed(), SimClock::kMinSpeed);
}

TEST(SimClock, PauseStopsTheStepsAndSingleStepTakesOne) {
  SimClock c(kDt);
  EXPECT_EQ(c.Advance(0.010), 5);
  c.TogglePause();
  EXPECT_TRUE(c.Paused());
  EXPECT_EQ(c.Advance(0.010), 0);
  EXPECT_EQ(c.Advance(5.0), 0) << "paused wall time is not owed afterwards";
  c.RequestStep();
  EXPECT_EQ(c.Advance(0.010), 1);
  EXPECT_EQ(c.Advance(0.010), 0) << "one step per request";
  c.TogglePause();
  EXPECT_EQ(c.Advance(0.010), 5) << "resumed: no backlog from the pause or the step";
  EXPECT_EQ(c.Steps(), 11u);
}

// Step (N) advances a learner period, 50 steps, at most the cap a frame
TEST(SimClock, AStepRequestCanSpanFrames) {
  SimClock c(kDt, 20);
  c.SetPaused(true);
  c.RequestStep(50);
  EXPECT_EQ(c.Advance(0.016), 20);
  EXPECT_EQ(c.Advance(0.016), 20);
  EXPECT_EQ(c.Advance(0.016), 10);
  EXPECT_EQ(c.Advance(0.016), 0);
  EXPECT_EQ(c.Steps(), 50u);
  c.RequestStep(0);
  EXPECT_EQ(c.Advance(0.016), 0);
}

// "behind the wall clock" is about now: it fades once the game keeps up, and Reset clears it
TEST(SimClock, TheLagFadesOnceCaughtUpAndResetClearsIt) {
  SimClock c(kDt, 100);
  c.Advance(1.0);  // 500 steps due, 100 taken
  EXPECT_EQ(c.DroppedSteps(), 400u);
  EXPECT_NEAR(c.RecentLag(), 0.8, 1e-9);
  for (int i = 0; i < 60 * 20; ++i) c.Advance(1.0 / 60);  // 20 s keeping up
  EXPECT_LT(c.RecentLag(), 0.005);                        // under what the panel shows
  EXPECT_EQ(c.DroppedSteps(), 400u) << "the run's total is kept";
  c.Advance(1.0);
  EXPECT_GT(c.RecentLag(), 0.5);
  c.Reset();
  EXPECT_EQ(c.RecentLag(), 0.0);
}

TEST(SimClock, ASlowFrameIsCappedAndTheBacklogDropped) {
  SimClock c(kDt, 100);
  EXPECT_EQ(c.Advance(1.0), 100) << "a 1 s frame asks for 500 steps";
  EXPECT_EQ(c.DroppedSteps(), 400u);
  // the next frames are normal again: no spiral
  EXPECT_EQ(c.Advance(0.010), 5);
  EXPECT_EQ(c.Advance(0.010), 5);
  // garbage wall times take nothing
  EXPECT_EQ(c.Advance(-1.0), 0);
  EXPECT_EQ(c.Advance(std::nan("")), 0);
  EXPECT_EQ(c.Advance(INFINITY), 0);
}

TEST(SimClock, NoDriftOverAMinuteOfFrames) {
  // 60 Hz frames (1/60 s is no whole number of 2 ms steps)
  {
    SimClock c(kDt);
    EXPECT_EQ(RunFrames(c, 1.0 / 60.0, 60.0), 30000u);
    EXPECT_EQ(c.DroppedSteps(), 0u);
  }
  // jittery frames between 5 and 30 ms summing to 60 s, at each speed: within one step
  for (double speed : {0.25, 1.0, 3.0, 8.0}) {
    SimClock c(kDt, 1000);
    c.SetSpeed(speed);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> frame(0.005, 0.030);
    double wall = 0;
    while (wall < 60.0) {
      const double f = std::min(frame(rng), 60.0 - wall);
      wall += f;
      c.Advance(f);
      // never ahead of the wall clock, never a step behind
      ASSERT_LE(c.SimTime(), wall * speed + 1e-6);
      ASSERT_GT(c.SimTime(), wall * speed - kDt - 1e-6);
    }
    EXPECT_NEAR(c.SimTime(), 60.0 * speed, kDt) << speed;
  }
}

TEST(SimClock, ResetStartsAtZeroKeepingSpeedAndPause) {
  SimClock c(kDt);
  c.SetSpeed(2);
  c.Advance(0.1);
  c.SetPaused(true);
  c.Reset();
  EXPECT_EQ(c.Steps(), 0u);
  EXPECT_EQ(c.Speed(), 2.0);
  EXPECT_TRUE(c.Paused());
}

TEST(SimClock, RefusesABadStep) {
  EXPECT_THROW(SimClock(0.0), sticky::core::ArgumentError);
  EXPECT_THROW(SimClock(kDt, 0), sticky::core::ArgumentError);
}

}  // namespace
