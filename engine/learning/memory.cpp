#include "sticky/learning/memory.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <tuple>

#include "metric_kernels.h"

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

float Metric::operator()(float dist_sq, float cos_theta) const {
  switch (doublings_) {
    case 0:
      return Eval<0>(dist_sq, cos_theta);
    case 1:
      return Eval<1>(dist_sq, cos_theta);
    case 2:
      return Eval<2>(dist_sq, cos_theta);
    case 3:
      return Eval<3>(dist_sq, cos_theta);
    default:
      return General(dist_sq, cos_theta);
  }
}

template <int K>
float Metric::Eval(float dist_sq, float cos_theta) const {
  return detail::AngularTerm<K>(cos_theta) + detail::Sqrt(dist_sq) * inv_mp_;
}
template float Metric::Eval<0>(float, float) const;
template float Metric::Eval<1>(float, float) const;
template float Metric::Eval<2>(float, float) const;
template float Metric::Eval<3>(float, float) const;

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
    case 0:
      return SearchImpl<0>(p, u, bounds, budget);
    case 1:
      return SearchImpl<1>(p, u, bounds, budget);
    case 2:
      return SearchImpl<2>(p, u, bounds, budget);
    case 3:
      return SearchImpl<3>(p, u, bounds, budget);
    default:
      return SearchImpl<-1>(p, u, bounds, budget);
  }
}

namespace {

#if defined(__SSE2__)
// The metric of Metric::Eval<K> (K >= 0) for four lanes at once, with the same operations in
// the same order as the scalar loops, so bit for bit the same d: maxps/minps as Max0/Clamp1
// (both return their second operand for max(-0, +0)), sqrtps as sqrtss, no FMA.
template <int K>
inline __m128 Distance4(const float* x, const float* y, const float* z, const float* ux,
                        const float* uy, const float* uz, __m128 qx, __m128 qy, __m128 qz,
                        __m128 qux, __m128 quy, __m128 quz, __m128 inv_mp) {
  const __m128 dx = _mm_sub_ps(_mm_load_ps(x), qx);
  const __m128 dy = _mm_sub_ps(_mm_load_ps(y), qy);
  const __m128 dz = _mm_sub_ps(_mm_load_ps(z), qz);
  __m128 c =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_load_ps(ux), qux), _mm_mul_ps(_mm_load_ps(uy), quy)),
                 _mm_mul_ps(_mm_load_ps(uz), quz));
  const __m128 dsq =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
  const __m128 one = _mm_set1_ps(1.0f);
  for (int k = 0; k < K; ++k) {
    const __m128 m = _mm_max_ps(c, _mm_setzero_ps());
    c = _mm_sub_ps(_mm_mul_ps(_mm_mul_ps(_mm_set1_ps(2.0f), m), m), one);
  }
  c = _mm_min_ps(_mm_max_ps(c, _mm_set1_ps(-1.0f)), one);
  return _mm_add_ps(_mm_sub_ps(one, c), _mm_mul_ps(_mm_sqrt_ps(dsq), inv_mp));
}
#endif

}  // namespace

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
  const int64_t base =
      c[0] + static_cast<int64_t>(grid_) * (c[1] + static_cast<int64_t>(grid_) * c[2]);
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
  int compared = 0;
#if defined(__SSE2__)
  const __m128 qx = _mm_set1_ps(qp[0]), qy = _mm_set1_ps(qp[1]), qz = _mm_set1_ps(qp[2]);
  const __m128 qux = _mm_set1_ps(qu[0]), quy = _mm_set1_ps(qu[1]), quz = _mm_set1_ps(qu[2]);
  // the same float as the metric's own 1 / M_p
  const __m128 inv_mp = _mm_set1_ps(static_cast<float>(1.0 / metric.mp()));
  __m128 best4 = _mm_set1_ps(best);
#endif
  const Chunk* const chunks = chunks_.data();
  const uint32_t* const next = next_.data();
  const size_t limit =
      budget > 0 ? std::min(steps.size(), static_cast<size_t>(budget)) : steps.size();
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
    // the head (a whole chunk, or one half of one: a mask of its lanes), then full chunks
    const uint32_t head = heads_[v];
    const uint32_t count = (head & 3u) + 1, high = (head >> 2) & 1u;
    uint32_t ci = head >> 4;
    uint32_t link = ci << 1 | high;
    unsigned mask = ((1u << count) - 1) << (2 * high);
    compared += static_cast<int>(count) - 4;
    for (;;) {
      compared += 4;
      const Chunk& ch = chunks[ci];
#if defined(__SSE2__)
      if constexpr (K >= 0) {
        const __m128 d =
            Distance4<K>(ch.x, ch.y, ch.z, ch.ux, ch.uy, ch.uz, qx, qy, qz, qux, quy, quz, inv_mp);
        unsigned hits = static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(d, best4))) & mask;
        if (hits) {
          alignas(16) float ds[4];
          _mm_store_ps(ds, d);
          do {
            const int l = std::countr_zero(hits);
            hits &= hits - 1;
            const uint32_t slot = ch.slot[l];
            if (ds[l] < best || (ds[l] == best && slot < best_slot)) {
              best = ds[l];
              best_slot = slot;
              prune2 = best * best * mp2 * 1.0001f;
            }
          } while (hits);
          best4 = _mm_set1_ps(best);
        }
      } else
#endif
      {
        for (unsigned m = mask; m; m &= m - 1) {
          const int l = std::countr_zero(m);
          const float dx = ch.x[l] - qp[0], dy = ch.y[l] - qp[1], dz = ch.z[l] - qp[2];
          const float cosv = ch.ux[l] * qu[0] + ch.uy[l] * qu[1] + ch.uz[l] * qu[2];
          const float dsq = dx * dx + dy * dy + dz * dz;
          float d;
          if constexpr (K >= 0) {
            d = metric.Eval<K>(dsq, cosv);
          } else {
            d = metric.General(dsq, cosv);
          }
          const uint32_t slot = ch.slot[l];
          if (d < best || (d == best && slot < best_slot)) {
            best = d;
            best_slot = slot;
            prune2 = best * best * mp2 * 1.0001f;
          }
        }
      }
      ci = next[link];
      if (ci == kNone) break;
      link = ci << 1;
      mask = 0xFu;
    }
  }
  r.slot = best_slot;
  r.d = best;
  r.compared = compared;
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
  // every lane of every chunk, one at a time, through the library metric; a lane is in use if
  // it and the first lane of its half hold a slot (a free half keeps a link in its second)
  for (const Chunk& ch : chunks_) {
    for (int l = 0; l < 4; ++l) {
      const uint32_t i = ch.slot[l];
      if (i == kNone || ch.slot[l & ~1] == kNone) continue;
      const float dx = ch.x[l] - qp[0], dy = ch.y[l] - qp[1], dz = ch.z[l] - qp[2];
      const float cosv = ch.ux[l] * qu[0] + ch.uy[l] * qu[1] + ch.uz[l] * qu[2];
      const float d = metric(dx * dx + dy * dy + dz * dz, cosv);
      ++r.compared;
      if (d < best || (d == best && i < r.slot)) {
        best = d;
        r.slot = i;
      }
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
  cold_[slot].set_deletion(deletion);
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
  cold_[slot].set_deletion(deletion);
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
  s.deletion = c.deletion();
  return s;
}

bool PrototypeMemory::Less(uint32_t a, uint32_t b) const {
  const uint64_t da = cold_[a].deletion(), db = cold_[b].deletion();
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
    r.deletion = c.deletion();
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
    c.set_deletion(r.deletion);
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
