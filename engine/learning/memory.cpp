#include "sticky/learning/memory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace sticky::learning {
namespace {

constexpr double kPi = 3.14159265358979323846;

// the number of double-angle steps k with pi / (2 M_a) = 2^k, or -1
int DoublingsFor(double ma) {
  for (int k = 0; k <= 6; ++k) {
    const double ma_k = kPi / std::ldexp(2.0, k);
    if (std::abs(ma - ma_k) < 1e-12 * ma_k) return k;
  }
  return -1;
}

}  // namespace

std::vector<VoxelOffset> MakeOffsetList(double voxel, double bound) {
  std::vector<VoxelOffset> list;
  const int r = static_cast<int>(std::ceil(bound / voxel)) + 1;
  for (int dz = -r; dz <= r; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        // gap between the voxels along each axis: (|d| - 1) voxels, none for |d| <= 1
        auto gap = [&](int d) { return std::max(std::abs(d) - 1, 0) * voxel; };
        const double dk = std::sqrt(gap(dx) * gap(dx) + gap(dy) * gap(dy) + gap(dz) * gap(dz));
        if (dk <= bound * (1.0 + 1e-12)) list.push_back({dx, dy, dz, dk});
      }
  // nearest first; (0,0,0) leads its tie group, then the others in a fixed order
  std::stable_sort(list.begin(), list.end(), [](const VoxelOffset& a, const VoxelOffset& b) {
    const int na = std::abs(a.dx) + std::abs(a.dy) + std::abs(a.dz);
    const int nb = std::abs(b.dx) + std::abs(b.dy) + std::abs(b.dz);
    return std::tie(a.dk, na) < std::tie(b.dk, nb);
  });
  return list;
}

Metric::Metric(double mp, double ma)
    : mp_(mp),
      ma_(ma),
      inv_mp_(static_cast<float>(1.0 / mp)),
      doublings_(DoublingsFor(ma) <= 3 ? DoublingsFor(ma) : -1),
      factor_(static_cast<float>(kPi / (2.0 * ma))) {}

float Metric::General(float dist_sq, float cos_theta) const {
  const float theta = std::acos(detail::Clamp1(cos_theta));
  const float angular = 1.0f - std::cos(std::min(static_cast<float>(kPi), factor_ * theta));
  return angular + detail::Sqrt(dist_sq) * inv_mp_;
}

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
      s.push_back({o.dx, o.dy, o.dz,
                   o.dx + static_cast<int64_t>(grid_) * (o.dy + static_cast<int64_t>(grid_) * o.dz),
                   static_cast<float>(o.dk / mp)});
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
  hot_.reserve(first);
  cold_.reserve(first);
  heap_.reserve(first);
}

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

SearchResult PrototypeMemory::Search(const Vec3& p, const Vec3& u, Bounds bounds,
                                     int budget) const {
  switch ((bounds == Bounds::kPredict ? predict_metric_ : merge_metric_).doublings()) {
    case 0: return SearchImpl<0>(p, u, bounds, budget);
    case 1: return SearchImpl<1>(p, u, bounds, budget);
    case 2: return SearchImpl<2>(p, u, bounds, budget);
    case 3: return SearchImpl<3>(p, u, bounds, budget);
    default: return SearchImpl<-1>(p, u, bounds, budget);
  }
}

template <int K>
SearchResult PrototypeMemory::SearchImpl(const Vec3& p, const Vec3& u, Bounds bounds,
                                         int budget) const {
  const auto& steps = bounds == Bounds::kPredict ? predict_steps_ : merge_steps_;
  const Metric& metric = bounds == Bounds::kPredict ? predict_metric_ : merge_metric_;
  const int reach = bounds == Bounds::kPredict ? predict_reach_ : merge_reach_;
  SearchResult r;
  // a query outside the cube searches from its projection onto the cube: distances from the
  // projection never exceed those from the query, so the voxel bounds stay valid
  int c[3];
  VoxelCoords(p, c);
  const int64_t base = c[0] + static_cast<int64_t>(grid_) * (c[1] + static_cast<int64_t>(grid_) * c[2]);
  const float qp[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                       static_cast<float>(p.z())};
  const float qu[3] = {static_cast<float>(u.x()), static_cast<float>(u.y()),
                       static_cast<float>(u.z())};
  // squared gap from the query point (projected into the cube) to the voxel at offset d along
  // each axis, shrunk a little so that rounding can only keep a voxel, never drop one: a voxel
  // farther than best * M_p from the query holds no prototype that can win
  float gap2[3][2 * kMaxReach + 1];
  for (int k = 0; k < 3; ++k) {
    const double lo = min_corner_[k] + c[k] * voxel_;
    const double f = std::clamp(p[k], lo, lo + voxel_) - lo;  // offset inside the voxel
    for (int d = -reach; d <= reach; ++d) {
      const double g = std::max({0.0, d * voxel_ - f, f - (d + 1) * voxel_});
      gap2[k][d + reach] = static_cast<float>(g * g * (1.0 - 1e-6));
    }
  }
  const float mp2 = static_cast<float>(metric.mp() * metric.mp());
  float best = 1.0f;  // only d <= 1 matches
  float prune2 = mp2 * 1.0001f;
  uint32_t best_slot = kNone;
  const size_t limit = budget > 0 ? std::min(steps.size(), static_cast<size_t>(budget))
                                  : steps.size();
  for (size_t k = 0; k < steps.size(); ++k) {
    const Step& s = steps[k];
    // every prototype in this voxel or a later one scores at least d_k / M_p
    if (s.dk_scaled > best) break;
    if (k == limit) {
      r.cut = true;
      break;
    }
    ++r.voxels;
    const int x = c[0] + s.dx, y = c[1] + s.dy, z = c[2] + s.dz;
    if (static_cast<unsigned>(x) >= static_cast<unsigned>(grid_) ||
        static_cast<unsigned>(y) >= static_cast<unsigned>(grid_) ||
        static_cast<unsigned>(z) >= static_cast<unsigned>(grid_))
      continue;
    const size_t v = static_cast<size_t>(base + s.delta);
    if (!((occupied_[v >> 6] >> (v & 63)) & 1u)) continue;
    if (gap2[0][s.dx + reach] + gap2[1][s.dy + reach] + gap2[2][s.dz + reach] > prune2) continue;
    for (uint32_t i = heads_[v]; i != kNone; i = hot_[i].next) {
      const Hot& h = hot_[i];
      const float dx = h.p[0] - qp[0], dy = h.p[1] - qp[1], dz = h.p[2] - qp[2];
      const float cosv = h.u[0] * qu[0] + h.u[1] * qu[1] + h.u[2] * qu[2];
      const float dsq = dx * dx + dy * dy + dz * dz;
      float d;
      if constexpr (K >= 0) {
        d = metric.Eval<K>(dsq, cosv);
      } else {
        d = metric.General(dsq, cosv);
      }
      ++r.compared;
      if (d < best || (d == best && i < best_slot)) {
        best = d;
        best_slot = i;
        prune2 = best * best * mp2 * 1.0001f;
      }
    }
  }
  r.slot = best_slot;
  r.d = best;
  return r;
}

SearchResult PrototypeMemory::BruteForce(const Vec3& p, const Vec3& u, Bounds bounds) const {
  const Metric& metric = bounds == Bounds::kPredict ? predict_metric_ : merge_metric_;
  const float qp[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                       static_cast<float>(p.z())};
  const float qu[3] = {static_cast<float>(u.x()), static_cast<float>(u.y()),
                       static_cast<float>(u.z())};
  SearchResult r;
  float best = 1.0f;
  for (uint32_t i = 0; i < hot_.size(); ++i) {
    if (cold_[i].heap_pos == kNone) continue;
    const Hot& h = hot_[i];
    const float dx = h.p[0] - qp[0], dy = h.p[1] - qp[1], dz = h.p[2] - qp[2];
    const float cosv = h.u[0] * qu[0] + h.u[1] * qu[1] + h.u[2] * qu[2];
    const float d = metric(dx * dx + dy * dy + dz * dz, cosv);
    ++r.compared;
    if (d < best || (d == best && i < r.slot)) {
      best = d;
      r.slot = i;
    }
  }
  r.d = best;
  return r;
}

Vec3 PrototypeMemory::MatchDirection(const Prototype& proto) const {
  // the paper's literal query compares outgoing velocities; the project's the incoming one
  const Vec3 u = literal_match_ ? proto.v : proto.VIn();
  return u.normalized();
}

void PrototypeMemory::Encode(uint32_t slot, const Prototype& proto) {
  Hot& h = hot_[slot];
  Cold& c = cold_[slot];
  const Vec3 u = MatchDirection(proto);
  for (int k = 0; k < 3; ++k) {
    h.p[k] = static_cast<float>(proto.p[k]);
    h.u[k] = static_cast<float>(u[k]);
    c.v[k] = static_cast<float>(proto.v[k]);
  }
  c.a = static_cast<float>(proto.a);
  c.q[0] = static_cast<float>(proto.T.w());
  c.q[1] = static_cast<float>(proto.T.x());
  c.q[2] = static_cast<float>(proto.T.y());
  c.q[3] = static_cast<float>(proto.T.z());
}

void PrototypeMemory::Link(uint32_t slot) {
  const uint32_t v = VoxelOf(hot_[slot].p);
  hot_[slot].next = heads_[v];
  heads_[v] = slot;
  occupied_[v >> 6] |= uint64_t{1} << (v & 63);
}

void PrototypeMemory::Unlink(uint32_t slot) {
  const uint32_t v = VoxelOf(hot_[slot].p);
  uint32_t* link = &heads_[v];
  while (*link != slot) link = &hot_[*link].next;
  *link = hot_[slot].next;
  if (heads_[v] == kNone) occupied_[v >> 6] &= ~(uint64_t{1} << (v & 63));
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
    slot = static_cast<uint32_t>(hot_.size());
    if (hot_.size() == hot_.capacity()) {
      // grow by doubling, but never past the memory bound: at the bound nothing is wasted
      const size_t cap = std::min(max_, std::max<size_t>(2 * hot_.capacity(), 16));
      hot_.reserve(cap);
      cold_.reserve(cap);
      heap_.reserve(cap);
    }
    hot_.push_back({});
    cold_.push_back({});
  }
  Encode(slot, proto);
  cold_[slot].blends = 0;
  cold_[slot].deletion = deletion;
  Link(slot);
  heap_.push_back(slot);
  cold_[slot].heap_pos = static_cast<uint32_t>(heap_.size() - 1);
  SiftUp(heap_.size() - 1);
  return slot;
}

void PrototypeMemory::Update(uint32_t slot, const Prototype& proto, uint32_t blends,
                             uint64_t deletion) {
  // a blend can carry p into a neighbouring voxel: relink (cheap, lists are short)
  Unlink(slot);
  Encode(slot, proto);
  Link(slot);
  cold_[slot].blends = blends;
  cold_[slot].deletion = deletion;
  HeapFix(cold_[slot].heap_pos);
}

void PrototypeMemory::Remove(uint32_t slot) {
  Unlink(slot);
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
  const Hot& h = hot_[slot];
  const Cold& c = cold_[slot];
  StoredPrototype s;
  s.proto.p = Vec3(h.p[0], h.p[1], h.p[2]);
  s.proto.v = Vec3(c.v[0], c.v[1], c.v[2]);
  s.proto.a = c.a;
  s.proto.T = Quat(c.q[0], c.q[1], c.q[2], c.q[3]).normalized();
  s.blends = c.blends;
  s.deletion = c.deletion;
  return s;
}

bool PrototypeMemory::Less(uint32_t a, uint32_t b) const {
  const uint64_t da = cold_[a].deletion, db = cold_[b].deletion;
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
    if (s >= cold_.size() || cold_[s].heap_pos != kNone) return false;
  // voxel lists: each live slot once, in the voxel of its position; bitmap matches heads
  size_t listed = 0;
  for (size_t v = 0; v < heads_.size(); ++v) {
    const bool bit = (occupied_[v >> 6] >> (v & 63)) & 1u;
    if (bit != (heads_[v] != kNone)) return false;
    for (uint32_t i = heads_[v]; i != kNone; i = hot_[i].next) {
      if (i >= hot_.size() || cold_[i].heap_pos == kNone || VoxelOf(hot_[i].p) != v)
        return false;
      if (++listed > heap_.size()) return false;
    }
  }
  return listed == heap_.size();
}

size_t PrototypeMemory::MemoryBytes() const {
  return heads_.capacity() * sizeof(uint32_t) + occupied_.capacity() * sizeof(uint64_t) +
         hot_.capacity() * sizeof(Hot) + cold_.capacity() * sizeof(Cold) +
         heap_.capacity() * sizeof(uint32_t) + free_.capacity() * sizeof(uint32_t) +
         (predict_steps_.capacity() + merge_steps_.capacity()) * sizeof(Step) +
         (predict_offsets_.capacity() + merge_offsets_.capacity()) * sizeof(VoxelOffset);
}

std::vector<PrototypeMemory::RawSlot> PrototypeMemory::ExportSlots() const {
  std::vector<RawSlot> out(cold_.size());
  for (uint32_t s = 0; s < cold_.size(); ++s) {
    const Hot& h = hot_[s];
    const Cold& c = cold_[s];
    RawSlot& r = out[s];
    r.alive = c.heap_pos != kNone;
    if (!r.alive) continue;
    for (int k = 0; k < 3; ++k) {
      r.f[k] = h.p[k];
      r.f[3 + k] = h.u[k];
      r.f[6 + k] = c.v[k];
    }
    r.f[9] = c.a;
    for (int k = 0; k < 4; ++k) r.f[10 + k] = c.q[k];
    r.blends = c.blends;
    r.deletion = c.deletion;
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
    if (!Inside(Vec3(r.f[0], r.f[1], r.f[2]))) return fail("a stored prototype lies outside the cube");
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
  m.hot_.assign(slots.size(), Hot{});
  m.cold_.assign(slots.size(), Cold{});
  for (uint32_t s = 0; s < slots.size(); ++s) {
    const RawSlot& r = slots[s];
    Cold& c = m.cold_[s];
    c.heap_pos = kNone;
    if (!r.alive) continue;
    Hot& h = m.hot_[s];
    for (int k = 0; k < 3; ++k) {
      h.p[k] = r.f[k];
      h.u[k] = r.f[3 + k];
      c.v[k] = r.f[6 + k];
    }
    c.a = r.f[9];
    for (int k = 0; k < 4; ++k) c.q[k] = r.f[10 + k];
    c.blends = r.blends;
    c.deletion = r.deletion;
    m.Link(s);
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
