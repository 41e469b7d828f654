// The Plots panel's history: a ring of the newest samples, oldest first.
#include "sticky/gui/history.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "humanoid.h"
#include "sticky/core/error.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scenarios/scenario.h"

namespace {

using sticky::gui::History;
using sticky::gui::HistorySample;

HistorySample At(double t) {
  HistorySample s;
  s.t = t;
  s.force_n = 10 * t;
  return s;
}

TEST(History, KeepsItsCapacityInOrder) {
  History h(5);
  EXPECT_EQ(h.Capacity(), 5u);
  EXPECT_TRUE(h.Empty());
  for (int i = 0; i < 3; ++i) h.Push(At(i));
  ASSERT_EQ(h.Size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(h.At(i).t, static_cast<double>(i));
  EXPECT_EQ(h.Newest().t, 2.0);
  EXPECT_THROW(h.At(3), sticky::core::ArgumentError);
}

TEST(History, AfterWrappingItKeepsTheNewestOldestFirst) {
  History h(5);
  for (int i = 0; i < 13; ++i) h.Push(At(i));
  ASSERT_EQ(h.Size(), 5u);
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(h.At(i).t, 8.0 + static_cast<double>(i)) << i;
  const std::vector<float> f = h.Series([](const HistorySample& s) { return s.force_n; });
  EXPECT_EQ(f, (std::vector<float>{80, 90, 100, 110, 120}));
}

TEST(History, ResetClearsIt) {
  History h(4);
  for (int i = 0; i < 6; ++i) h.Push(At(i));
  h.Clear();
  EXPECT_TRUE(h.Empty());
  EXPECT_TRUE(h.Series([](const HistorySample& s) { return s.t; }).empty());
  h.Push(At(42));
  ASSERT_EQ(h.Size(), 1u);
  EXPECT_EQ(h.At(0).t, 42.0);
  EXPECT_EQ(h.Capacity(), 4u);
}

// fed by a game's log rows: 30 s at 10 Hz fill the 300 samples, with the row's figures
TEST(History, FedByAGameKeepsTheLast30Seconds) {
  const std::string src = STICKY_SOURCE_DIR;
  const auto model = sticky::testing::Humanoid();
  sticky::game::SessionConfig cfg;
  cfg.scenario = sticky::scenarios::LoadScenario(src + "/assets/scenarios/circle.toml");
  sticky::game::Session session(model, cfg);
  History h(300);
  int rows = 0;
  while (session.Time() < 35.0 - 1e-9) {
    if (session.Step()) {
      h.Push(session);
      ++rows;
    }
  }
  EXPECT_EQ(rows, 350);
  ASSERT_EQ(h.Size(), 300u);
  EXPECT_NEAR(h.At(0).t, 5.1, 1e-9);
  EXPECT_NEAR(h.Newest().t, 35.0, 1e-9);
  const sticky::game::LogRow& row = session.LastRow();
  EXPECT_EQ(h.Newest().force_n, row.force_n);
  EXPECT_EQ(h.Newest().prototypes, static_cast<double>(row.prototypes));
  EXPECT_EQ(h.Newest().knot_shifts, row.knot_shift);
  EXPECT_EQ(h.Newest().knot_shifts_total, session.Controller().Status().shifts);
  EXPECT_EQ(h.Newest().prediction_error, session.Controller().Status().prediction_error);
  EXPECT_GE(h.Newest().prediction_error, 0.0);
  EXPECT_GT(h.Newest().force_n, 0.5) << "in contact";
}

}  // namespace
