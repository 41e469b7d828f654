// The prototype memory's core: its setup, storing, updating, removing and reading prototypes,
// the self-check and the bytes it holds.
#include "sticky/learning/memory.h"

#include <algorithm>

namespace sticky::learning {

PrototypeMemory::PrototypeMemory(const LearnerParams& params)
    : grid_(params.grid),
      voxel_(params.voxel),
      inv_voxel_(1.0 / params.voxel),
      max_(static_cast<size_t>(params.max_prototypes)),
      literal_match_(params.literal_match),
      predict_metric_(params.mp, params.ma),
      merge_metric_(params.mp_merge, params.ma_merge),
      predict_offsets_(MakeOffsetList(params.voxel, params.mp)),
      merge_offsets_(MakeOffsetList(params.voxel, params.mp_merge)) {
  const double half = 0.5 * grid_ * voxel_;
  min_corner_ = Vec3(params.center_x, params.center_y, params.center_z) - Vec3::Constant(half);
  const size_t n = static_cast<size_t>(grid_) * grid_ * grid_;
  heads_.assign(n, kNone);
  occupied_.assign((n + 63) / 64, 0);
  auto steps = [&](const std::vector<VoxelOffset>& offs, double mp) {
    std::vector<Step> s;
    for (const auto& o : offs)
      s.push_back({static_cast<int32_t>(o.dx + grid_ * (o.dy + grid_ * o.dz)),
                   static_cast<float>(o.dk / mp), static_cast<int8_t>(o.dx),
                   static_cast<int8_t>(o.dy), static_cast<int8_t>(o.dz)});
    return s;
  };
  predict_steps_ = steps(predict_offsets_, params.mp);
  merge_steps_ = steps(merge_offsets_, params.mp_merge);
  auto reach = [](const std::vector<VoxelOffset>& offs) {
    int r = 0;
    for (const auto& o : offs) r = std::max({r, std::abs(o.dx), std::abs(o.dy), std::abs(o.dz)});
    return r;
  };
  predict_offsets_.shrink_to_fit();
  merge_offsets_.shrink_to_fit();
  predict_steps_.shrink_to_fit();
  merge_steps_.shrink_to_fit();
  predict_reach_ = reach(predict_offsets_);
  merge_reach_ = reach(merge_offsets_);
  // slots grow to the memory bound and no further
  const size_t first = std::min<size_t>(max_, 1024);
  cold_.reserve(first);
  heap_.reserve(first);
}

Vec3 PrototypeMemory::MatchDirection(const Prototype& proto) const {
  // the paper's literal query compares outgoing velocities; the project's the incoming one
  const Vec3 u = literal_match_ ? proto.v : proto.VIn();
  return u.normalized();
}

void PrototypeMemory::EncodeHot(const Prototype& proto, float pu[6]) const {
  const Vec3 dir = MatchDirection(proto);
  for (int k = 0; k < 3; ++k) {
    pu[k] = static_cast<float>(proto.p[k]);
    pu[3 + k] = static_cast<float>(dir[k]);
  }
}

void PrototypeMemory::EncodeCold(uint32_t slot, const Prototype& proto) {
  Cold& c = cold_[slot];
  for (int k = 0; k < 3; ++k) c.v[k] = static_cast<float>(proto.v[k]);
  c.a = static_cast<float>(proto.a);
  c.q[0] = static_cast<float>(proto.T.w());
  c.q[1] = static_cast<float>(proto.T.x());
  c.q[2] = static_cast<float>(proto.T.y());
  c.q[3] = static_cast<float>(proto.T.z());
}

uint32_t PrototypeMemory::Insert(const Prototype& proto, uint64_t deletion) {
  if (!Inside(proto.p)) return kNone;
  if (heap_.size() >= max_) {
    Remove(heap_[0]);
    ++deletions_;
  }
  uint32_t slot;
  if (!free_.empty()) {
    slot = free_.back();
    free_.pop_back();
  } else {
    slot = static_cast<uint32_t>(cold_.size());
    if (cold_.size() == cold_.capacity()) {
      // grow by doubling, but never past the memory bound: at the bound nothing is wasted
      const size_t cap = std::min(max_, std::max<size_t>(2 * cold_.capacity(), 16));
      cold_.reserve(cap);
      heap_.reserve(cap);
    }
    cold_.push_back({});
  }
  float pu[6];
  EncodeHot(proto, pu);
  EncodeCold(slot, proto);
  cold_[slot].blends = 0;
  cold_[slot].SetDeletion(deletion);
  Place(slot, pu);
  heap_.push_back(slot);
  cold_[slot].heap_pos = static_cast<uint32_t>(heap_.size() - 1);
  SiftUp(heap_.size() - 1);
  return slot;
}

void PrototypeMemory::Update(uint32_t slot, const Prototype& proto, uint32_t blends,
                             uint64_t deletion) {
  float pu[6], old[6];
  EncodeHot(proto, pu);
  const uint32_t loc = cold_[slot].loc;
  ReadLane(loc, old);
  if (VoxelOf(old) == VoxelOf(pu)) {
    // the usual blend: it stays in its voxel, and in its lane
    WriteLane(loc, pu, slot);
  } else {
    // a blend carried p into another voxel
    Unplace(slot);
    Place(slot, pu);
  }
  EncodeCold(slot, proto);
  cold_[slot].blends = blends;
  cold_[slot].SetDeletion(deletion);
  HeapFix(cold_[slot].heap_pos);
}

void PrototypeMemory::Remove(uint32_t slot) {
  Unplace(slot);
  cold_[slot].loc = kNone;
  const size_t pos = cold_[slot].heap_pos;
  const uint32_t last = heap_.back();
  heap_.pop_back();
  cold_[slot].heap_pos = kNone;
  if (last != slot) {
    HeapSet(pos, last);
    HeapFix(pos);
  }
  free_.push_back(slot);
}

StoredPrototype PrototypeMemory::Get(uint32_t slot) const {
  const Cold& c = cold_[slot];
  float pu[6] = {};  // a free slot has no position any more
  if (c.loc != kNone) ReadLane(c.loc, pu);
  StoredPrototype s;
  s.proto.p = Vec3(pu[0], pu[1], pu[2]);
  s.proto.v = Vec3(c.v[0], c.v[1], c.v[2]);
  s.proto.a = c.a;
  s.proto.T = Quat(c.q[0], c.q[1], c.q[2], c.q[3]).normalized();
  s.blends = c.blends;
  s.deletion = c.Deletion();
  return s;
}

bool PrototypeMemory::CheckInvariants() const {
  // heap: order, positions, and every live slot in it once
  size_t alive = 0;
  for (uint32_t s = 0; s < cold_.size(); ++s)
    if (cold_[s].heap_pos != kNone) ++alive;
  if (alive != heap_.size() || heap_.size() > max_) return false;
  for (size_t i = 0; i < heap_.size(); ++i) {
    const uint32_t s = heap_[i];
    if (s >= cold_.size() || cold_[s].heap_pos != i) return false;
    if (i > 0 && Less(s, heap_[(i - 1) / 2])) return false;
  }
  if (free_.size() + heap_.size() != cold_.size()) return false;
  for (uint32_t s : free_)
    if (s >= cold_.size() || cold_[s].heap_pos != kNone || cold_[s].loc != kNone) return false;
  // voxel chains: each live slot once, in the voxel of its position, where its loc says; the
  // head half a chunk of 1-2 or a whole chunk of 3-4, then full chunks; empty lanes cleared;
  // the bitmap matches the heads; every half of every chunk in exactly one chain or free list
  if (next_.size() != 2 * chunks_.size()) return false;
  std::vector<char> used(next_.size(), 0);  // per half
  size_t listed = 0;
  auto lane_clear = [&](uint32_t loc) {
    float pu[6];
    return ReadLane(loc, pu) == kNone && std::all_of(pu, pu + 6, [](float f) { return f == 0.0f; });
  };
  // lanes first .. first + lanes - 1 of chunk ci: the first count in use, the rest cleared
  auto check = [&](uint32_t ci, uint32_t first, uint32_t lanes, uint32_t count, size_t v) {
    for (uint32_t l = first; l < first + lanes; ++l) {
      const uint32_t loc = ci << 2 | l;
      if (l >= first + count) {
        if (!lane_clear(loc)) return false;
        continue;
      }
      float pu[6];
      const uint32_t s = ReadLane(loc, pu);
      if (s >= cold_.size() || cold_[s].heap_pos == kNone || cold_[s].loc != loc) return false;
      if (VoxelOf(pu) != v || ++listed > heap_.size()) return false;
    }
    return true;
  };
  auto take = [&](uint32_t e) {
    if (e >= used.size() || used[e]) return false;
    used[e] = 1;
    return true;
  };
  for (size_t v = 0; v < heads_.size(); ++v) {
    const uint32_t head = heads_[v];
    const bool bit = (occupied_[v >> 6] >> (v & 63)) & 1u;
    if (bit != (head != kNone)) return false;
    if (head == kNone) continue;
    const uint32_t c = head >> 4, count = (head & 3u) + 1, high = (head >> 2) & 1u;
    uint32_t ci;
    if (head & kHalfBit) {
      if (count > 2 || !take(c << 1 | high) || !check(c, 2 * high, 2, count, v)) return false;
      ci = next_[c << 1 | high];
    } else {
      if (count < 3 || high || !take(c << 1) || !take(c << 1 | 1u) || !check(c, 0, 4, count, v))
        return false;
      ci = next_[c << 1];
    }
    for (; ci != kNone; ci = next_[ci << 1]) {
      if (!take(ci << 1) || !take(ci << 1 | 1u) || !check(ci, 0, 4, 4, v)) return false;
    }
  }
  if (listed != heap_.size()) return false;
  for (uint32_t ci = free_chunks_; ci != kNone; ci = next_[ci << 1]) {
    if (!take(ci << 1) || !take(ci << 1 | 1u) || next_[ci << 1 | 1u] != kNone) return false;
    for (uint32_t l = 0; l < 4; ++l)
      if (!lane_clear(ci << 2 | l)) return false;
  }
  uint32_t prev = kNone;
  std::vector<uint32_t> free_halves;
  for (uint32_t e = free_halves_; e != kNone; prev = e, e = next_[e]) {
    if (!take(e)) return false;
    const Chunk& ch = chunks_[e >> 1];
    const uint32_t l = 2 * (e & 1u);
    if (ch.slot[l] != kNone || ch.slot[l + 1] != prev) return false;
    for (const float* a : {ch.x, ch.y, ch.z, ch.ux, ch.uy, ch.uz})
      if (a[l] != 0.0f || a[l + 1] != 0.0f) return false;
    free_halves.push_back(e);
  }
  // the other half of a free half is in a chain (two free halves make a free chunk)
  for (uint32_t e : free_halves)
    if (HalfIsFree(e ^ 1u)) return false;
  return std::find(used.begin(), used.end(), 0) == used.end();
}

size_t PrototypeMemory::MemoryBytes() const {
  return heads_.capacity() * sizeof(uint32_t) + occupied_.capacity() * sizeof(uint64_t) +
         chunks_.capacity() * sizeof(Chunk) + next_.capacity() * sizeof(uint32_t) +
         cold_.capacity() * sizeof(Cold) + heap_.capacity() * sizeof(uint32_t) +
         free_.capacity() * sizeof(uint32_t) +
         (predict_steps_.capacity() + merge_steps_.capacity()) * sizeof(Step) +
         (predict_offsets_.capacity() + merge_offsets_.capacity()) * sizeof(VoxelOffset);
}

}  // namespace sticky::learning
