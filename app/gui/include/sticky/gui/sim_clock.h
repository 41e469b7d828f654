// Real-time keeping for the window: how many fixed simulation steps each drawn frame takes,
// from the wall time since the last frame, the speed and pause. No window, no GL.
//
// The clock keeps the simulated time the wall clock asks for (the sum of wall time times
// speed while running) and the steps taken; a frame takes the steps that bring the step
// count up to that time. Counting whole steps against a running total (not subtracting dt
// from an accumulator frame after frame) keeps the simulation within one step of the wall
// clock however long it runs. A slow frame takes at most max_steps_per_frame; the backlog
// beyond that is dropped (the simulation falls behind the wall clock instead of spiralling).
#pragma once

#include <algorithm>
#include <cstdint>

namespace sticky::gui {

class SimClock {
 public:
  static constexpr double kMinSpeed = 0.25, kMaxSpeed = 8.0;

  /// dt: the simulation's fixed step (s); max_steps_per_frame >= 1.
  explicit SimClock(double dt = 0.002, int max_steps_per_frame = 100);

  /// A frame came `wall_dt` seconds after the last: the steps to take now (0 while paused,
  /// but for a requested single step). Negative or non-finite wall_dt counts as 0.
  int Advance(double wall_dt);

  /// Clamped to [kMinSpeed, kMaxSpeed]; a non-finite value leaves the speed as it is.
  void SetSpeed(double speed);
  double Speed() const { return speed_; }
  void SetPaused(bool paused) { paused_ = paused; }
  void TogglePause() { paused_ = !paused_; }
  bool Paused() const { return paused_; }
  /// `steps` steps from the next Advance on, paused or not (in addition to the running
  /// steps), at most max_steps_per_frame a frame; a request replaces one not yet taken.
  void RequestStep(int steps = 1) { requested_ = std::max(steps, 0); }
  /// Back to time 0 (the session was rebuilt); speed and pause are kept.
  void Reset();

  double Dt() const { return dt_; }
  int MaxStepsPerFrame() const { return max_steps_; }
  uint64_t Steps() const { return steps_; }
  double SimTime() const { return static_cast<double>(steps_) * dt_; }
  /// Steps the cap dropped so far (how far the simulation fell behind the wall clock).
  uint64_t DroppedSteps() const { return dropped_; }
  /// s the simulation fell behind lately: the dropped time, fading over kLagSeconds of wall
  /// time, so a warning of it clears once the game keeps up (and on Reset).
  double RecentLag() const { return recent_ * dt_; }
  static constexpr double kLagSeconds = 3.0;

 private:
  double dt_;
  int max_steps_;
  double speed_ = 1.0;
  bool paused_ = false;
  int requested_ = 0;
  uint64_t steps_ = 0, dropped_ = 0;
  double recent_ = 0;  // dropped steps, fading
  // the simulated time the wall clock asks for, in steps (a fraction of one pending)
  double due_steps_ = 0;
};

}  // namespace sticky::gui
