// The nearest-first search: the sorted voxel offsets, the search over them four lanes at a
// time, and the brute force it is checked against.
#include "sticky/learning/memory.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <tuple>

#include "metric_kernels.h"

namespace sticky::learning {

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

SearchResult PrototypeMemory::Search(const Vec3& p, const Vec3& u, Bounds bounds,
                                     int budget) const {
  switch ((bounds == Bounds::kPredict ? predict_metric_ : merge_metric_).Doublings()) {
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
  const float mp2 = static_cast<float>(metric.MatchBound() * metric.MatchBound());
  float best = 1.0f;  // only d <= 1 matches
  float prune2 = mp2 * 1.0001f;
  uint32_t best_slot = kNone;
  int compared = 0;
#if defined(__SSE2__)
  const __m128 qx = _mm_set1_ps(qp[0]), qy = _mm_set1_ps(qp[1]), qz = _mm_set1_ps(qp[2]);
  const __m128 qux = _mm_set1_ps(qu[0]), quy = _mm_set1_ps(qu[1]), quz = _mm_set1_ps(qu[2]);
  // the same float as the metric's own 1 / M_p
  const __m128 inv_mp = _mm_set1_ps(static_cast<float>(1.0 / metric.MatchBound()));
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

}  // namespace sticky::learning
