// The retention heap: the live slots ordered by deletion index, the next to go on top.
#include "sticky/learning/memory.h"

namespace sticky::learning {

bool PrototypeMemory::Less(uint32_t a, uint32_t b) const {
  const uint64_t da = cold_[a].Deletion(), db = cold_[b].Deletion();
  return da < db || (da == db && a < b);
}

void PrototypeMemory::HeapSet(size_t i, uint32_t slot) {
  heap_[i] = slot;
  cold_[slot].heap_pos = static_cast<uint32_t>(i);
}

void PrototypeMemory::SiftUp(size_t i) {
  const uint32_t slot = heap_[i];
  while (i > 0) {
    const size_t parent = (i - 1) / 2;
    if (!Less(slot, heap_[parent])) break;
    HeapSet(i, heap_[parent]);
    i = parent;
  }
  HeapSet(i, slot);
}

void PrototypeMemory::SiftDown(size_t i) {
  const uint32_t slot = heap_[i];
  const size_t n = heap_.size();
  for (;;) {
    size_t child = 2 * i + 1;
    if (child >= n) break;
    if (child + 1 < n && Less(heap_[child + 1], heap_[child])) ++child;
    if (!Less(heap_[child], slot)) break;
    HeapSet(i, heap_[child]);
    i = child;
  }
  HeapSet(i, slot);
}

void PrototypeMemory::HeapFix(size_t i) {
  if (i > 0 && Less(heap_[i], heap_[(i - 1) / 2])) {
    SiftUp(i);
  } else {
    SiftDown(i);
  }
}

}  // namespace sticky::learning
