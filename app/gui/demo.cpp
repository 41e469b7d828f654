#include "sticky/gui/demo.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace sticky::gui {

std::vector<DemoStage> DemoTour::DefaultStages() {
  // the times are the scenarios' own (assets/scenarios/*.toml): lead-then-follow's follow,
  // shove's shove, paper-session's turn (DemoTour.TheStagesShowTheirMomentsAndTheCaptionsMeetThem)
  return {
      {"circle",
       "The taught circle",
       0,
       42,
       {{0,
         "The partner's hand (skin colour) leads a 10 cm circle, one lap every 6 s. The "
         "robot keeps its palm on that hand with a light push."},
        {7,
         "The dots are prototypes: small pieces of the path the robot remembers. Watch them "
         "fill in the circle. New ones are dark blue; they turn green, then yellow, as the "
         "hands pass them again.",
         Shot::kLoop},
        {18,
         "The green line ahead of the hand is the robot's guess of where the hands go next. "
         "It bends round the circle: the robot has learnt it.",
         Shot::kLoop},
        {30,
         "The red arrow is the contact force, about 5 N: a light touch, as between two "
         "people's hands.",
         Shot::kContact}}},
      {"figure-eight",
       "Learning a new loop",
       0,
       48,
       {{0,
         "A new shape: a figure eight, 8 s a lap. The robot starts again with an empty "
         "memory."},
        {10,
         "New prototypes appear along both loops as the hands go round. Nobody tells the "
         "robot the shape: it learns it from the hand it touches.",
         Shot::kLoop},
        {24,
         "Look at the crossing in the middle: the path goes through it twice. The robot "
         "tells the two ways apart by the direction the hand moves.",
         Shot::kLoop},
        {38, "The green guess now follows the eight: the new loop is learnt.", Shot::kLoop}}},
      {"lead-then-follow",
       "The robot leads",
       40,
       45,
       {{40,
         "A twisted loop (the paper's Fig. 5). The partner has led it for 40 s already, and "
         "the robot has learnt it.",
         Shot::kLoop},
        {52, "In a few seconds the partner stops leading and only keeps a light touch.",
         Shot::kContact},
        {60,
         "The partner now lets the robot lead: watch the robot carry the loop on by "
         "itself.",
         Shot::kContact},
        {70,
         "The robot's hand now moves from its memory: it plays back the loop it learnt, and "
         "the partner follows.",
         Shot::kLoop}}},
      {"shove",
       "A shove and the safety freeze",
       12,
       16,
       {{12,
         "The taught circle again. In a few seconds the partner will shove the robot's hand "
         "hard."},
        {19.5, "Now: a sudden, hard shove."},
        {20.5,
         "The robot froze: a safety limit tripped, and the red banner at the top says in "
         "plain words which part went too fast or too far. It holds still instead of fighting "
         "the push."},
        {24,
         "A frozen robot stays frozen until a person has looked and presses Resume (the "
         "banner's button, or Enter)."}}},
      {"paper-session",
       "The paper's session",
       150,
       60,
       {{150,
         "The paper's session, 2.5 minutes in. The partner keeps circling, but has slowly "
         "moved the circle up toward the robot's left shoulder."},
        {162,
         "The dots show where the hands have been. The circle has moved, and the robot "
         "keeps learning wherever the partner takes it."},
        {180,
         "Now the partner moves the circling the other way, toward the robot's right shoulder."},
        {194,
         "The robot's memory has a fixed size: prototypes it does not meet again are "
         "forgotten in time, so it can play for as long as it likes."},
        {204, "That was the whole tour. It starts again from the beginning."}}},
  };
}

DemoTour::DemoTour(std::vector<DemoStage> stages, bool loop)
    : stages_(std::move(stages)), loop_(loop) {
  if (stages_.empty()) stages_.push_back({"circle", "The circle", 0, 30, {}});
}

double ShotSize(Shot shot) {
  switch (shot) {
    case Shot::kContact:
      return 0.6;
    case Shot::kLoop:
      return 0.9;
    case Shot::kWide:
      break;
  }
  return 0;
}

int DemoTour::CaptionIndexAt(double t) const {
  const DemoStage& s = Current();
  if (finished_ || t < s.start - 1e-9 || s.captions.empty()) return -1;
  int shown = 0;
  for (size_t i = 0; i < s.captions.size(); ++i)
    if (s.captions[i].at <= t + 1e-9) shown = static_cast<int>(i);
  return shown;
}

Shot DemoTour::ShotAt(double t) const {
  const int i = CaptionIndexAt(t);
  return i < 0 ? Shot::kWide : Current().captions[static_cast<size_t>(i)].shot;
}

std::string DemoTour::CaptionAt(double t) const {
  if (finished_) return kFinalCaption;
  const DemoStage& s = Current();
  if (t < s.start - 1e-9) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "Skipping ahead to %.0f s into this game ...", s.start);
    return buf;
  }
  const Caption* shown = nullptr;
  for (const Caption& c : s.captions)
    if (c.at <= t + 1e-9 || !shown) shown = &c;
  return shown ? shown->text : std::string();
}

double DemoTour::EndTime() const {
  return Current().start + Current().seconds + held_;
}

bool DemoTour::Update(double t) {
  if (finished_ || !std::isfinite(t)) return false;
  // the time spent held pushes the stage's end on
  if (hold_ && last_t_ >= 0 && t > last_t_) held_ += t - last_t_;
  last_t_ = t;
  if (t < EndTime()) return false;
  if (index_ + 1 < stages_.size()) {
    Enter(index_ + 1);
    return true;
  }
  if (loop_) {
    Enter(0);
    return true;
  }
  finished_ = true;
  return false;
}

void DemoTour::Next() {
  Enter((index_ + 1) % stages_.size());
}

void DemoTour::Previous() {
  Enter((index_ + stages_.size() - 1) % stages_.size());
}

void DemoTour::GoTo(size_t i) {
  Enter(std::min(i, stages_.size() - 1));
}

void DemoTour::Enter(size_t i) {
  index_ = i;
  held_ = 0;
  last_t_ = -1;
  finished_ = false;
}

}  // namespace sticky::gui
