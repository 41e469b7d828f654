// The last seconds of a game for the Plots panel: a fixed-capacity ring of samples, one per
// log row (History.FedByAGameKeepsTheLast30Seconds). No ImGui: it is only numbers.
#pragma once

#include <cstddef>
#include <vector>

#include "sticky/game/session.h"

namespace sticky::gui {

/// What one log row adds to the plots.
struct HistorySample {
  double t = 0;                  ///< s, simulated
  double force_n = 0;            ///< mean contact force over the row's window
  double prediction_error = -1;  ///< m, the controller's latest one-step error (-1: none yet)
  double prototypes = 0;
  double knot_shifts = 0;        ///< translations in the row's window
  double knot_shifts_total = 0;  ///< translations since the game began
};

/// The newest `capacity` samples, oldest first; older ones are overwritten.
class History {
 public:
  explicit History(size_t capacity = 300);

  void Push(const HistorySample& s);
  /// The sample of a log row (Session::Step() returned true): the row and the controller's
  /// latest prediction error and translation count.
  void Push(const game::Session& session);
  void Clear();

  size_t Size() const { return size_; }
  size_t Capacity() const { return ring_.size(); }
  bool Empty() const { return size_ == 0; }
  /// The i-th oldest sample kept (i < Size()).
  const HistorySample& At(size_t i) const;
  const HistorySample& Newest() const { return At(size_ - 1); }

  /// One field of every sample, oldest first, as floats for a plot.
  template <class Field>
  std::vector<float> Series(Field field) const {
    std::vector<float> out(size_);
    for (size_t i = 0; i < size_; ++i) out[i] = static_cast<float>(field(At(i)));
    return out;
  }

 private:
  std::vector<HistorySample> ring_;
  size_t head_ = 0;  // where the next sample goes
  size_t size_ = 0;
};

}  // namespace sticky::gui
