// The chunk pool: the chunks' lanes, and chunks whole and halved, taken and given back.
#include "sticky/learning/memory.h"

#include <algorithm>

namespace sticky::learning {

uint32_t PrototypeMemory::ReadLane(uint32_t loc, float pu[6]) const {
  const Chunk& c = chunks_[loc >> 2];
  const uint32_t l = loc & 3u;
  pu[0] = c.x[l];
  pu[1] = c.y[l];
  pu[2] = c.z[l];
  pu[3] = c.ux[l];
  pu[4] = c.uy[l];
  pu[5] = c.uz[l];
  return c.slot[l];
}

void PrototypeMemory::WriteLane(uint32_t loc, const float pu[6], uint32_t slot) {
  Chunk& c = chunks_[loc >> 2];
  const uint32_t l = loc & 3u;
  c.x[l] = pu[0];
  c.y[l] = pu[1];
  c.z[l] = pu[2];
  c.ux[l] = pu[3];
  c.uy[l] = pu[4];
  c.uz[l] = pu[5];
  c.slot[l] = slot;
  cold_[slot].loc = loc;
}

void PrototypeMemory::ClearLane(uint32_t loc) {
  Chunk& c = chunks_[loc >> 2];
  const uint32_t l = loc & 3u;
  c.x[l] = c.y[l] = c.z[l] = 0.0f;
  c.ux[l] = c.uy[l] = c.uz[l] = 0.0f;
  c.slot[l] = kNone;
}

void PrototypeMemory::MoveLane(uint32_t from, uint32_t to) {
  float pu[6];
  const uint32_t slot = ReadLane(from, pu);
  WriteLane(to, pu, slot);
  ClearLane(from);
}

uint32_t PrototypeMemory::NewChunk() {
  uint32_t c = free_chunks_;
  if (c != kNone) {
    free_chunks_ = next_[2 * c];
    next_[2 * c] = kNone;
    return c;
  }
  c = static_cast<uint32_t>(chunks_.size());
  if (chunks_.size() == chunks_.capacity()) {
    // grow by an eighth: the spare capacity counts per prototype (still amortised O(1))
    const size_t cap = chunks_.capacity() + std::max<size_t>(chunks_.capacity() / 8, 64);
    chunks_.reserve(cap);
    next_.reserve(2 * cap);
  }
  chunks_.emplace_back();
  next_.push_back(kNone);
  next_.push_back(kNone);
  for (uint32_t l = 0; l < 4; ++l) ClearLane(c << 2 | l);
  return c;
}

void PrototypeMemory::FreeChunk(uint32_t c) {
  for (uint32_t l = 0; l < 4; ++l) ClearLane(c << 2 | l);
  next_[2 * c] = free_chunks_;
  next_[2 * c + 1] = kNone;
  free_chunks_ = c;
}

// A free half (of a chunk whose other half is in use) holds slot kNone in its first lane and
// its backward link in the slot of its second.
bool PrototypeMemory::HalfIsFree(uint32_t e) const {
  return chunks_[e >> 1].slot[2 * (e & 1u)] == kNone;
}

uint32_t& PrototypeMemory::HalfPrev(uint32_t e) {
  return chunks_[e >> 1].slot[2 * (e & 1u) + 1];
}

void PrototypeMemory::PushFreeHalf(uint32_t e) {
  next_[e] = free_halves_;
  HalfPrev(e) = kNone;
  if (free_halves_ != kNone) HalfPrev(free_halves_) = e;
  free_halves_ = e;
}

void PrototypeMemory::UnlinkFreeHalf(uint32_t e) {
  const uint32_t prev = HalfPrev(e), after = next_[e];
  (prev == kNone ? free_halves_ : next_[prev]) = after;
  if (after != kNone) HalfPrev(after) = prev;
  next_[e] = kNone;
  HalfPrev(e) = kNone;
}

uint32_t PrototypeMemory::NewHalf() {
  if (free_halves_ != kNone) {
    const uint32_t e = free_halves_;
    UnlinkFreeHalf(e);
    return e;
  }
  // split a whole chunk: the high half waits in the free list
  const uint32_t c = NewChunk();
  PushFreeHalf(c << 1 | 1u);
  return c << 1;
}

void PrototypeMemory::FreeHalf(uint32_t e) {
  ClearLane((e >> 1) << 2 | 2 * (e & 1u));
  ClearLane((e >> 1) << 2 | (2 * (e & 1u) + 1));
  next_[e] = kNone;
  const uint32_t other = e ^ 1u;
  if (HalfIsFree(other)) {
    // both halves free: the chunk is whole again
    UnlinkFreeHalf(other);
    FreeChunk(e >> 1);
  } else {
    PushFreeHalf(e);
  }
}

}  // namespace sticky::learning
