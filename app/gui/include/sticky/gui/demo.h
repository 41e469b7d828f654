// `sticky-hands gui --demo`: a guided tour for a teacher showing the game to students. A
// sequence of stages, each a scenario played for a while with captions that change at given
// times of the game. No GL, no ImGui: the app asks which caption to show at the session's
// time and when to move on, and starts the next stage's session itself.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace sticky::gui {

/// A caption shown from the session's time `at` (s) until the next one.
/// What the camera shows while a caption is up: the preset's wide view, the two hands close
/// (the contact, the force, the robot's hand as it leads), or the loop around them (the
/// prototypes, the predicted path, a new loop).
enum class Shot { kWide, kContact, kLoop };
/// m: the height each shot shows at the contact (kWide: the preset's own view).
double ShotSize(Shot shot);

struct Caption {
  double at = 0;
  std::string text;
  Shot shot = Shot::kWide;
};

/// One stage: a scenario played over the session's times [start, start + seconds].
struct DemoStage {
  std::string scenario;  ///< a name in assets/scenarios
  std::string title;     ///< a few words for the stage's heading
  /// where the stage starts in the scenario's time; the app plays the session up to it as
  /// fast as it can (the caption meanwhile says it is skipping ahead)
  double start = 0;
  double seconds = 30;
  std::vector<Caption> captions;  ///< in time order, the first at or before `start`
};

class DemoTour {
 public:
  /// The shipped tour: the taught circle, a new loop learnt, the robot leading, a shove and
  /// its safety freeze, the paper's session.
  static std::vector<DemoStage> DefaultStages();

  /// stages not empty; loop: after the last stage the tour starts again, else it stays on
  /// the last one (Finished) with its final caption.
  explicit DemoTour(std::vector<DemoStage> stages = DefaultStages(), bool loop = true);

  size_t StageIndex() const { return index_; }
  size_t StageCount() const { return stages_.size(); }
  const DemoStage& Current() const { return stages_[index_]; }
  const std::vector<DemoStage>& Stages() const { return stages_; }

  /// The caption at the session's time t: before the stage's start, a line saying it is
  /// skipping ahead; at the end of a tour that does not loop, the final caption.
  std::string CaptionAt(double t) const;
  /// The shot of the caption shown at t, and which caption it is (-1 while skipping ahead):
  /// the app moves the camera to each caption's shot once.
  Shot ShotAt(double t) const;
  int CaptionIndexAt(double t) const;
  /// The session's time at which the current stage ends (its start + seconds + the time
  /// spent held).
  double EndTime() const;
  /// The session's time now. True when the stage changed (it ran out): the app starts the
  /// new Current() stage's session. While held, the stage's end moves on with the time.
  bool Update(double t);

  /// The user is busy with the game (dragging the partner's hand, ...): the stage does not
  /// run out while held.
  void SetHold(bool hold) { hold_ = hold; }
  bool Held() const { return hold_; }
  /// Done (a tour that does not loop, past its last stage's end).
  bool Finished() const { return finished_; }

  /// The next or previous stage (wrapping round); the app starts its session.
  void Next();
  void Previous();
  /// Stage i (clamped to the last).
  void GoTo(size_t i);

  static constexpr const char* kFinalCaption =
      "That is the end of the tour. Press Previous to see a stage again.";

 private:
  void Enter(size_t i);

  std::vector<DemoStage> stages_;
  bool loop_;
  size_t index_ = 0;
  bool hold_ = false, finished_ = false;
  double held_ = 0;     // session time spent held in this stage
  double last_t_ = -1;  // the last Update's time (< 0: none yet in this stage)
};

}  // namespace sticky::gui
