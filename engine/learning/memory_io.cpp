// The memory as raw slots: exported for saving, imported after checking, compared.
#include "sticky/learning/memory.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace sticky::learning {

std::vector<PrototypeMemory::RawSlot> PrototypeMemory::ExportSlots() const {
  std::vector<RawSlot> out(cold_.size());
  for (uint32_t s = 0; s < cold_.size(); ++s) {
    const Cold& c = cold_[s];
    RawSlot& r = out[s];
    r.alive = c.heap_pos != kNone;
    if (!r.alive) continue;
    ReadLane(c.loc, r.f);
    for (int k = 0; k < 3; ++k) r.f[6 + k] = c.v[k];
    r.f[9] = c.a;
    for (int k = 0; k < 4; ++k) r.f[10 + k] = c.q[k];
    r.blends = c.blends;
    r.deletion = c.Deletion();
  }
  return out;
}

bool PrototypeMemory::Import(const std::vector<RawSlot>& slots, const std::vector<uint32_t>& heap,
                             const std::vector<uint32_t>& free_slots, uint64_t deletions,
                             std::string* why) {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (slots.size() >= kNone) return fail("too many slots");
  size_t alive = 0;
  for (const auto& r : slots) {
    if (!r.alive) continue;
    ++alive;
    for (float x : r.f)
      if (!std::isfinite(x)) return fail("a stored prototype holds a non-finite value");
    if (!Inside(Vec3(r.f[0], r.f[1], r.f[2])))
      return fail("a stored prototype lies outside the cube");
    if (!(r.f[9] > 0.0f)) return fail("a stored prototype has a non-positive speed ratio");
  }
  if (alive > max_) return fail("more prototypes than max_prototypes");
  if (heap.size() != alive || free_slots.size() + alive != slots.size())
    return fail("heap or free list does not match the live slots");
  std::vector<char> seen(slots.size(), 0);
  for (uint32_t s : heap) {
    if (s >= slots.size() || !slots[s].alive || seen[s]) return fail("heap lists a wrong slot");
    seen[s] = 1;
  }
  for (uint32_t s : free_slots) {
    if (s >= slots.size() || slots[s].alive || seen[s]) return fail("free list lists a wrong slot");
    seen[s] = 1;
  }
  // build into a copy, so that a failure leaves this memory as it was
  PrototypeMemory m = *this;
  std::fill(m.heads_.begin(), m.heads_.end(), kNone);
  std::fill(m.occupied_.begin(), m.occupied_.end(), 0);
  m.chunks_.clear();
  m.next_.clear();
  m.free_chunks_ = m.free_halves_ = kNone;
  m.cold_.assign(slots.size(), Cold{});
  for (uint32_t s = 0; s < slots.size(); ++s) {
    const RawSlot& r = slots[s];
    Cold& c = m.cold_[s];
    c.heap_pos = kNone;
    c.loc = kNone;
    if (!r.alive) continue;
    for (int k = 0; k < 3; ++k) c.v[k] = r.f[6 + k];
    c.a = r.f[9];
    for (int k = 0; k < 4; ++k) c.q[k] = r.f[10 + k];
    c.blends = r.blends;
    c.SetDeletion(r.deletion);
    m.Place(s, r.f);
  }
  m.heap_ = heap;
  for (size_t i = 0; i < heap.size(); ++i) m.cold_[heap[i]].heap_pos = static_cast<uint32_t>(i);
  for (size_t i = 1; i < heap.size(); ++i)
    if (m.Less(heap[i], heap[(i - 1) / 2])) return fail("heap order is broken");
  m.free_ = free_slots;
  m.deletions_ = deletions;
  *this = std::move(m);
  return true;
}

bool PrototypeMemory::operator==(const PrototypeMemory& o) const {
  if (cold_.size() != o.cold_.size() || heap_ != o.heap_ || free_ != o.free_ ||
      deletions_ != o.deletions_)
    return false;
  for (uint32_t s = 0; s < cold_.size(); ++s) {
    if ((cold_[s].heap_pos == kNone) != (o.cold_[s].heap_pos == kNone)) return false;
  }
  const auto a = ExportSlots(), b = o.ExportSlots();
  for (size_t s = 0; s < a.size(); ++s) {
    if (!a[s].alive) continue;
    if (!std::equal(a[s].f, a[s].f + 14, b[s].f) || a[s].blends != b[s].blends ||
        a[s].deletion != b[s].deletion)
      return false;
  }
  return true;
}

}  // namespace sticky::learning
