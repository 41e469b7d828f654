#include "sticky/gui/sim_clock.h"
#include "sticky/core/error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sticky::gui {

SimClock::SimClock(double dt, int max_steps_per_frame) : dt_(dt), max_steps_(max_steps_per_frame) {
  if (!(dt > 0) || !std::isfinite(dt)) throw core::ArgumentError("SimClock: dt must be > 0");
  if (max_steps_per_frame < 1)
    throw core::ArgumentError("SimClock: max_steps_per_frame must be >= 1");
}

int SimClock::Advance(double wall_dt) {
  if (!std::isfinite(wall_dt) || wall_dt < 0) wall_dt = 0;
  if (!paused_) due_steps_ += wall_dt * speed_ / dt_;
  recent_ *= std::exp(-wall_dt / kLagSeconds);
  // the steps that bring the count up to the time due (a hair under a whole step counts: the
  // rounding of wall_dt / dt must not lose a step now and then)
  const double whole = std::floor(due_steps_ + 1e-7);
  int n = whole > static_cast<double>(steps_)
              ? static_cast<int>(std::min<double>(whole - static_cast<double>(steps_), 1e9))
              : 0;
  if (n > max_steps_) {
    // drop the backlog: the time due is what the cap allows
    dropped_ += static_cast<uint64_t>(n - max_steps_);
    recent_ += static_cast<double>(n - max_steps_);
    n = max_steps_;
    due_steps_ = static_cast<double>(steps_ + static_cast<uint64_t>(n)) + (due_steps_ - whole);
  }
  if (requested_ > 0) {
    // requested steps move the time due with them (else the running clock would skip them)
    const int room = paused_ ? max_steps_ : max_steps_ - n;
    const int k = std::clamp(requested_, 0, std::max(room, 0));
    requested_ -= k;
    n += k;
    due_steps_ += k;
  }
  steps_ += static_cast<uint64_t>(n);
  return n;
}

void SimClock::SetSpeed(double speed) {
  if (!std::isfinite(speed)) return;
  speed_ = std::clamp(speed, kMinSpeed, kMaxSpeed);
}

void SimClock::Reset() {
  steps_ = 0;
  due_steps_ = 0;
  requested_ = 0;
  recent_ = 0;
}

}  // namespace sticky::gui
