// The demo's tour with no window: its stages in order, each naming a shipped scenario and
// covering the moment it is there to show; the caption at a time; the stage's end, held
// while the user plays; Next and Previous.
#include "sticky/gui/demo.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sticky/scenarios/scenario.h"

namespace {

using sticky::gui::Caption;
using sticky::gui::DemoStage;
using sticky::gui::DemoTour;
using sticky::gui::Shot;
using sticky::gui::ShotSize;

const std::string kScenarios = std::string(STICKY_SOURCE_DIR) + "/assets/scenarios";

sticky::scenarios::Scenario Load(const std::string& name) {
  return sticky::scenarios::LoadScenario(sticky::scenarios::ResolveScenario(name, kScenarios));
}

// the start of the scenario's first segment of this mode (-1: none)
double FirstSegment(const sticky::scenarios::Scenario& s, sticky::scenarios::PartnerMode mode) {
  for (const auto& seg : s.segments)
    if (seg.mode == mode) return seg.at;
  return -1;
}

TEST(DemoTour, TheStagesInTheirOrder) {
  const DemoTour tour;
  std::vector<std::string> names;
  for (const DemoStage& s : tour.Stages()) names.push_back(s.scenario);
  EXPECT_EQ(names, (std::vector<std::string>{"circle", "figure-eight", "lead-then-follow", "shove",
                                             "paper-session"}));
  EXPECT_EQ(tour.StageIndex(), 0u);
  EXPECT_EQ(tour.StageCount(), 5u);
}

TEST(DemoTour, EveryStageNamesAShippedScenarioAndStaysInsideIt) {
  const auto shipped = sticky::scenarios::ScenarioNames(kScenarios);
  double total = 0;
  for (const DemoStage& s : DemoTour::DefaultStages()) {
    SCOPED_TRACE(s.scenario);
    EXPECT_NE(std::find(shipped.begin(), shipped.end(), s.scenario), shipped.end());
    const auto scenario = Load(s.scenario);
    EXPECT_GE(s.start, 0.0);
    EXPECT_GT(s.seconds, 10.0) << "long enough to show something";
    EXPECT_LE(s.start + s.seconds, scenario.seconds) << "within the scenario's own length";
    EXPECT_FALSE(s.title.empty());
    // captions: some, in time order, the first at the start, all within the stage
    ASSERT_FALSE(s.captions.empty());
    EXPECT_DOUBLE_EQ(s.captions.front().at, s.start);
    for (size_t i = 0; i < s.captions.size(); ++i) {
      EXPECT_FALSE(s.captions[i].text.empty());
      EXPECT_LT(s.captions[i].at, s.start + s.seconds);
      if (i > 0) {
        EXPECT_GT(s.captions[i].at, s.captions[i - 1].at);
      }
    }
    total += s.seconds;
  }
  // a few minutes in all
  EXPECT_GT(total, 120.0);
  EXPECT_LT(total, 360.0);
}

TEST(DemoTour, TheStagesShowTheirMomentsAndTheCaptionsMeetThem) {
  using sticky::scenarios::PartnerMode;
  const DemoTour tour;
  // lead-then-follow: the switch to following inside the stage, a caption from that moment
  // saying the robot leads
  const DemoStage& lead = tour.Stages()[2];
  const double follow = FirstSegment(Load(lead.scenario), PartnerMode::kFollow);
  ASSERT_GT(follow, lead.start);
  EXPECT_LT(follow + 10, lead.start + lead.seconds) << "time to see the robot lead";
  DemoTour t = tour;
  t.GoTo(2);
  EXPECT_NE(t.CaptionAt(follow + 0.5).find("lets the robot lead"), std::string::npos)
      << t.CaptionAt(follow + 0.5);
  EXPECT_EQ(t.CaptionAt(follow - 0.5).find("lets the robot lead"), std::string::npos);

  // shove: the shove and a few seconds of the freeze inside the stage, the caption naming
  // the freeze just after
  const DemoStage& shove = tour.Stages()[3];
  const double at = FirstSegment(Load(shove.scenario), PartnerMode::kShove);
  ASSERT_GT(at, shove.start);
  EXPECT_LT(at + 5, shove.start + shove.seconds);
  t.GoTo(3);
  EXPECT_NE(t.CaptionAt(at + 1).find("froze"), std::string::npos) << t.CaptionAt(at + 1);
  EXPECT_EQ(t.CaptionAt(at - 2).find("froze"), std::string::npos);

  // paper-session: the turn toward the right shoulder (the third segment) inside the stage
  const DemoStage& paper = tour.Stages()[4];
  const auto segs = Load(paper.scenario).segments;
  ASSERT_GE(segs.size(), 3u);
  EXPECT_GT(segs[2].at, paper.start);
  EXPECT_LT(segs[2].at, paper.start + paper.seconds);
  t.GoTo(4);
  EXPECT_NE(t.CaptionAt(segs[2].at + 1).find("right shoulder"), std::string::npos);
}

// a small tour of two stages
std::vector<DemoStage> Two() {
  return {{"circle", "one", 0, 10, {{0, "first"}, {4, "second"}, {8, "third"}}},
          {"shove", "two", 5, 10, {{5, "later"}}}};
}

TEST(DemoTour, TheCaptionIsTheLastOneStartedAndSkippingBeforeTheStart) {
  DemoTour t(Two());
  EXPECT_EQ(t.CaptionAt(0), "first");
  EXPECT_EQ(t.CaptionAt(3.99), "first");
  EXPECT_EQ(t.CaptionAt(4), "second");
  EXPECT_EQ(t.CaptionAt(7), "second");
  EXPECT_EQ(t.CaptionAt(9.5), "third");
  EXPECT_EQ(t.CaptionAt(100), "third");
  t.Next();
  EXPECT_NE(t.CaptionAt(1).find("Skipping ahead to 5 s"), std::string::npos) << t.CaptionAt(1);
  EXPECT_EQ(t.CaptionAt(5), "later");
}

TEST(DemoTour, AStageEndsAtItsTimeAndTheTourLoops) {
  DemoTour t(Two());
  EXPECT_FALSE(t.Update(0));
  EXPECT_FALSE(t.Update(9.99));
  EXPECT_EQ(t.StageIndex(), 0u);
  EXPECT_TRUE(t.Update(10.0)) << "the stage ran out";
  EXPECT_EQ(t.StageIndex(), 1u);
  // the new session starts from 0: before its start (5 s) it is not over
  EXPECT_FALSE(t.Update(0));
  EXPECT_FALSE(t.Update(14.9));
  EXPECT_TRUE(t.Update(15.0));
  EXPECT_EQ(t.StageIndex(), 0u) << "looped";
  EXPECT_FALSE(t.Finished());
}

TEST(DemoTour, ATourThatDoesNotLoopStopsOnItsFinalCaption) {
  DemoTour t(Two(), /*loop=*/false);
  t.GoTo(1);
  EXPECT_FALSE(t.Update(15.0));
  EXPECT_TRUE(t.Finished());
  EXPECT_EQ(t.StageIndex(), 1u);
  EXPECT_EQ(t.CaptionAt(15.0), DemoTour::kFinalCaption);
  EXPECT_FALSE(t.Update(100.0)) << "stays";
  t.Previous();
  EXPECT_FALSE(t.Finished());
  EXPECT_EQ(t.StageIndex(), 0u);
  EXPECT_EQ(t.CaptionAt(0), "first");
}

TEST(DemoTour, AHoldKeepsTheStageGoingAsLongAsItLasts) {
  DemoTour t(Two());
  EXPECT_FALSE(t.Update(6));
  t.SetHold(true);
  EXPECT_TRUE(t.Held());
  EXPECT_FALSE(t.Update(9));
  EXPECT_FALSE(t.Update(12)) << "held past the end";
  EXPECT_DOUBLE_EQ(t.EndTime(), 16.0) << "the end moved on by the 6 s held";
  t.SetHold(false);
  EXPECT_FALSE(t.Update(15.9));
  EXPECT_TRUE(t.Update(16.0));
  EXPECT_EQ(t.StageIndex(), 1u);
  EXPECT_DOUBLE_EQ(t.EndTime(), 15.0) << "a new stage starts with no hold time";
}

TEST(DemoTour, NextAndPreviousWrapRoundAndGoToClamps) {
  DemoTour t;
  t.Previous();
  EXPECT_EQ(t.StageIndex(), 4u);
  t.Next();
  EXPECT_EQ(t.StageIndex(), 0u);
  t.Next();
  t.Next();
  EXPECT_EQ(t.StageIndex(), 2u);
  EXPECT_EQ(t.Current().scenario, "lead-then-follow");
  t.GoTo(99);
  EXPECT_EQ(t.StageIndex(), 4u);
  // an empty tour still has a stage to show
  DemoTour empty(std::vector<DemoStage>{});
  EXPECT_EQ(empty.StageCount(), 1u);
  EXPECT_FALSE(empty.Update(std::nan("")));
}

// the tour's camera never moved in on what the captions pointed at (issue 13): each caption
// has a shot, the close ones where a caption talks of the contact, the force or the loop
TEST(DemoTour, EachCaptionHasAShotThatMovesInOnWhatItTalksAbout) {
  DemoTour tour;
  EXPECT_EQ(tour.CaptionIndexAt(0), 0);
  EXPECT_EQ(tour.ShotAt(0), Shot::kWide) << "the circle's first caption: the whole scene";
  EXPECT_EQ(tour.CaptionIndexAt(31), 3);
  EXPECT_EQ(tour.ShotAt(31), Shot::kContact) << "the force arrow";
  EXPECT_EQ(tour.ShotAt(8), Shot::kLoop) << "the prototypes filling the circle";
  EXPECT_GT(ShotSize(Shot::kLoop), ShotSize(Shot::kContact));
  EXPECT_EQ(ShotSize(Shot::kWide), 0.0) << "the preset's own view";
  tour.GoTo(2);  // the robot leads, from 40 s
  EXPECT_EQ(tour.CaptionIndexAt(10), -1) << "skipping ahead";
  EXPECT_EQ(tour.ShotAt(10), Shot::kWide);
  EXPECT_EQ(tour.ShotAt(61), Shot::kContact) << "the robot's hand as it leads";
  tour.GoTo(3);  // the shove: the whole robot
  for (double t : {12.0, 20.0, 21.0, 25.0}) EXPECT_EQ(tour.ShotAt(t), Shot::kWide) << t;
  int close = 0;
  for (const DemoStage& stage : DemoTour::DefaultStages())
    for (const Caption& c : stage.captions) close += c.shot != Shot::kWide;
  EXPECT_GE(close, 8);
  // the freeze's caption says it in the banner's plain words and names the way out
  const auto captions = DemoTour::DefaultStages()[3].captions;
  bool plain = false, resume = false;
  for (const Caption& c : captions) {
    plain = plain || c.text.find("plain words") != std::string::npos;
    resume = resume || c.text.find("Enter") != std::string::npos;
  }
  EXPECT_TRUE(plain && resume);
}

}  // namespace
