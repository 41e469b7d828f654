// The voxel grid: the voxel a point falls in, and each voxel's chain of chunks as prototypes
// come and go.
#include "sticky/learning/memory.h"

#include <algorithm>
#include <cmath>

namespace sticky::learning {

void PrototypeMemory::VoxelCoords(const Vec3& p, int c[3]) const {
  for (int k = 0; k < 3; ++k) {
    const double f = std::floor((p[k] - min_corner_[k]) * inv_voxel_);
    c[k] = static_cast<int>(std::clamp(f, 0.0, static_cast<double>(grid_ - 1)));
  }
}

uint32_t PrototypeMemory::VoxelOf(const float p[3]) const {
  int c[3];
  VoxelCoords(Vec3(p[0], p[1], p[2]), c);
  return static_cast<uint32_t>(c[0] + grid_ * (c[1] + grid_ * c[2]));
}

bool PrototypeMemory::Inside(const Vec3& p) const {
  for (int k = 0; k < 3; ++k) {
    const double f = (p[k] - min_corner_[k]) * inv_voxel_;
    if (!(f >= 0.0 && f < grid_)) return false;
  }
  return true;
}

void PrototypeMemory::Place(uint32_t slot, const float pu[6]) {
  const uint32_t v = VoxelOf(pu);
  const uint32_t head = heads_[v];
  if (head == kNone) {
    // a voxel's first prototype: half a chunk
    const uint32_t e = NewHalf();
    heads_[v] = (e >> 1) << 4 | kHalfBit | (e & 1u) << 2;
    occupied_[v >> 6] |= uint64_t{1} << (v & 63);
    WriteLane((e >> 1) << 2 | 2 * (e & 1u), pu, slot);
    return;
  }
  const uint32_t c = head >> 4, count = (head & 3u) + 1;
  if (head & kHalfBit) {
    const uint32_t high = (head >> 2) & 1u, e = c << 1 | high;
    if (count == 1) {
      heads_[v] = head + 1;
      WriteLane(c << 2 | (2 * high + 1), pu, slot);
      return;
    }
    // a full half becomes a whole chunk of three
    const uint32_t w = NewChunk();
    next_[2 * w] = next_[e];
    MoveLane(c << 2 | 2 * high, w << 2);
    MoveLane(c << 2 | (2 * high + 1), w << 2 | 1u);
    FreeHalf(e);
    heads_[v] = w << 4 | 2u;
    WriteLane(w << 2 | 2u, pu, slot);
    return;
  }
  if (count == 3) {
    heads_[v] = head + 1;
    WriteLane(c << 2 | 3u, pu, slot);
    return;
  }
  // a full chunk: a new half in front of it
  const uint32_t e = NewHalf();
  next_[e] = c;
  heads_[v] = (e >> 1) << 4 | kHalfBit | (e & 1u) << 2;
  WriteLane((e >> 1) << 2 | 2 * (e & 1u), pu, slot);
}

void PrototypeMemory::Unplace(uint32_t slot) {
  const uint32_t loc = cold_[slot].loc;
  float pu[6];
  ReadLane(loc, pu);
  const uint32_t v = VoxelOf(pu);
  const uint32_t head = heads_[v];
  const uint32_t c = head >> 4, count = (head & 3u) + 1;
  const bool half = (head & kHalfBit) != 0;
  const uint32_t high = (head >> 2) & 1u, first = half ? 2 * high : 0;
  // the head's last entry fills the hole
  const uint32_t last = c << 2 | (first + count - 1);
  if (loc != last) {
    MoveLane(last, loc);
  } else {
    ClearLane(last);
  }
  if (half) {
    if (count == 2) {
      heads_[v] = head - 1;
      return;
    }
    // the half is empty: the next chunk (full) becomes the head
    const uint32_t e = c << 1 | high, rest = next_[e];
    FreeHalf(e);
    if (rest == kNone) {
      heads_[v] = kNone;
      occupied_[v >> 6] &= ~(uint64_t{1} << (v & 63));
    } else {
      heads_[v] = rest << 4 | 3u;
    }
    return;
  }
  if (count == 4) {
    heads_[v] = head - 1;
    return;
  }
  // two left: they move into half a chunk
  const uint32_t e = NewHalf();
  const uint32_t to = (e >> 1) << 2 | 2 * (e & 1u);
  next_[e] = next_[2 * c];
  MoveLane(c << 2, to);
  MoveLane(c << 2 | 1u, to + 1);
  FreeChunk(c);
  heads_[v] = (e >> 1) << 4 | kHalfBit | (e & 1u) << 2 | 1u;
}

}  // namespace sticky::learning
