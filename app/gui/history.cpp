#include "sticky/gui/history.h"
#include "sticky/core/error.h"

#include <algorithm>
#include <stdexcept>

namespace sticky::gui {

History::History(size_t capacity) : ring_(std::max<size_t>(capacity, 1)) {}

void History::Push(const HistorySample& s) {
  ring_[head_] = s;
  head_ = (head_ + 1) % ring_.size();
  size_ = std::min(size_ + 1, ring_.size());
}

void History::Push(const game::Session& session) {
  const game::LogRow& row = session.LastRow();
  const control::ControlStatus& st = session.Controller().Status();
  HistorySample s;
  s.t = row.t;
  s.force_n = row.force_n;
  s.prediction_error = st.prediction_error;
  s.prototypes = static_cast<double>(row.prototypes);
  s.knot_shifts = row.knot_shift;
  s.knot_shifts_total = st.shifts;
  Push(s);
}

void History::Clear() {
  head_ = 0;
  size_ = 0;
}

const HistorySample& History::At(size_t i) const {
  if (i >= size_) throw core::ArgumentError("History::At: no such sample");
  // the oldest is head_ once full, else 0
  const size_t oldest = size_ == ring_.size() ? head_ : 0;
  return ring_[(oldest + i) % ring_.size()];
}

}  // namespace sticky::gui
