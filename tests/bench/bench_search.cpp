// Nearest-prototype search on real memories of 20,000 prototypes (an improved learner's memory
// after a long drifting session, compact or wide workspace): the voxel search against brute
// force and against a nanoflann k-d tree on the same queries, speed and agreement; agreement
// against the search budget; warm and cold caches; and a what-if copy of the voxel search with
// the changes RESULTS.md proposes. See RESULTS.md.
//
// The k-d tree embeds each prototype as the 6-D point (p / M_p, lambda u). Any prototype with
// d <= 1 has theta <= M_a and |dp| <= M_p, so it lies within the embedded radius
// sqrt(1 + lambda^2 2 (1 - cos M_a)) of the query ("fixed ball"). For M_a = pi/4 there is a
// tighter bound that shrinks with the best d found so far, D: the angular term is
// a = 1 - cos 2 theta = 2g - g^2/2 >= g with g = 2 (1 - cos theta) (g <= 2 when theta <= pi/2,
// which d <= 1 implies), so E^2 = x^2 + lambda^2 g <= x^2 + lambda^2 a with x + a <= D, a convex
// function whose maximum over that triangle sits at a corner: E^2 <= max(D^2, lambda^2 D)
// ("shrinking ball"). Either way every candidate in the ball is re-ranked with the exact metric
// (sticky::learning::Metric, the memory's own function, on the memory's own floats, ties to the
// lower slot), so the answer must equal brute force.
#include <benchmark/benchmark.h>
#include <immintrin.h>
#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <time.h>

#include <Eigen/Core>

#include "sticky/learning/evaluate.h"
#include "sticky/learning/learner.h"
#include "sticky/learning/memory.h"
#include "sticky/learning/params.h"

#include "bench_common.h"

namespace {

using sticky::learning::Bounds;
using sticky::learning::kNone;
using sticky::learning::Learner;
using sticky::learning::LearnerParams;
using sticky::learning::Metric;
using sticky::learning::PrototypeMemory;
using sticky::learning::Quantile;
using sticky::learning::SearchResult;
using sticky::learning::Vec3;
using Clock = std::chrono::steady_clock;

constexpr size_t kSessionSamples = 200000;  // as bench_learner
constexpr uint32_t kSeed = 7;               // the same session as bench_learner
constexpr size_t kPrototypes = 20000;
constexpr size_t kQueries = 5000;
constexpr double kBestLambda = 0.5;  // the k-d tree's embedding weight used in the comparisons

struct Query {
  Vec3 p;
  Vec3 u;
};

// ---------------------------------------------------------------------------------------------
// k-d tree over the 6-D embedding, with exact re-ranking inside the radius search's callback

struct KdCloud {
  std::vector<std::array<float, 6>> pts;
  size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(uint32_t i, size_t d) const { return pts[i][d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<float, KdCloud, float, uint32_t>, KdCloud, 6, uint32_t>;

class KdSearch {
 public:
  KdSearch(const std::vector<PrototypeMemory::RawSlot>& slots, const LearnerParams& p,
           double lambda, bool shrink, size_t leaf)
      : metric_(p.mp, p.ma),
        inv_mp_(static_cast<float>(1.0 / p.mp)),
        lambda_(static_cast<float>(lambda)),
        shrink_(shrink) {
    for (uint32_t s = 0; s < slots.size(); ++s) {
      if (!slots[s].alive) continue;
      const float* f = slots[s].f;
      raw_.push_back({f[0], f[1], f[2], f[3], f[4], f[5]});
      slot_.push_back(s);
      cloud_.pts.push_back({f[0] * inv_mp_, f[1] * inv_mp_, f[2] * inv_mp_, lambda_ * f[3],
                            lambda_ * f[4], lambda_ * f[5]});
    }
    const double r2 = 1.0 + lambda * lambda * 2.0 * (1.0 - std::cos(p.ma));
    fixed_r2_ = Padded(r2);
    const auto t0 = Clock::now();
    tree_ = std::make_unique<KdTree>(6, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(leaf));
    build_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    bytes_ = tree_->usedMemory(*tree_) + cloud_.pts.capacity() * sizeof(cloud_.pts[0]) +
             raw_.capacity() * sizeof(raw_[0]) + slot_.capacity() * sizeof(slot_[0]);
  }

  SearchResult Search(const Vec3& p, const Vec3& u) const {
    Rerank r(*this, p, u);
    const float q[6] = {r.qp[0] * inv_mp_, r.qp[1] * inv_mp_, r.qp[2] * inv_mp_,
                        lambda_ * r.qu[0], lambda_ * r.qu[1], lambda_ * r.qu[2]};
    tree_->findNeighbors(r, q, nanoflann::SearchParams(0, 0.0f, false));
    SearchResult out;
    out.slot = r.best_slot;
    out.d = r.best;
    out.compared = r.compared;
    return out;
  }
  double build_ms() const { return build_ms_; }
  size_t bytes() const { return bytes_; }

 private:
  // float rounding in the embedding must never drop a candidate on the ball's edge
  static float Padded(double r2) { return static_cast<float>(r2 * (1.0 + 1e-3) + 1e-5); }

  struct Rerank {
    const KdSearch& k;
    float qp[3], qu[3];
    float best = 1.0f;  // only d <= 1 matches, as in the memory
    uint32_t best_slot = kNone;
    int compared = 0;
    float r2;
    Rerank(const KdSearch& ks, const Vec3& p, const Vec3& u)
        : k(ks),
          qp{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())},
          qu{static_cast<float>(u.x()), static_cast<float>(u.y()), static_cast<float>(u.z())},
          r2(ks.shrink_ ? Padded(std::max(1.0, double(ks.lambda_) * ks.lambda_)) : ks.fixed_r2_) {}
    size_t size() const { return best_slot == kNone ? 0 : 1; }
    bool full() const { return true; }
    float worstDist() const { return r2; }
    bool addPoint(float, uint32_t i) {
      // exactly the memory's arithmetic on the memory's floats
      const auto& h = k.raw_[i];
      const float dx = h[0] - qp[0], dy = h[1] - qp[1], dz = h[2] - qp[2];
      const float cosv = h[3] * qu[0] + h[4] * qu[1] + h[5] * qu[2];
      const float d = k.metric_(dx * dx + dy * dy + dz * dz, cosv);
      ++compared;
      const uint32_t s = k.slot_[i];
      if (d < best || (d == best && s < best_slot)) {
        best = d;
        best_slot = s;
        if (k.shrink_) {
          const double D = d;
          r2 = Padded(std::max(D * D, double(k.lambda_) * k.lambda_ * D));
        }
      }
      return true;
    }
  };

  Metric metric_;
  float inv_mp_, lambda_;
  bool shrink_;
  float fixed_r2_ = 0.0f;
  KdCloud cloud_;
  std::vector<std::array<float, 6>> raw_;  // p, u exactly as stored
  std::vector<uint32_t> slot_;
  std::unique_ptr<KdTree> tree_;
  double build_ms_ = 0.0;
  size_t bytes_ = 0;
};

// ---------------------------------------------------------------------------------------------
// What-if: the engine's search with the changes RESULTS.md proposes, on the same floats, so that
// each change can be measured alone and checked against brute force. Not the engine's code.
//  - inline metric: the metric of Metric::operator() (M_a = pi / 2^(K+1)) compiled into the loop
//    (the engine calls Metric::operator() out of line, once per prototype compared);
//  - point pruning: skip an offset-list voxel whose box lies farther than best d * M_p from the
//    query point itself (the list's d_k is the voxel-to-voxel distance, which for the merge
//    bound of 2 cm and 4 cm voxels is 0 for all 27 neighbours, so every merge search compares
//    every prototype of the 27 voxels);
//  - contiguous: prototypes stored sorted by voxel (CSR) instead of linked lists over slots;
//  - branch-free: the clamps as SSE max/min instructions. GCC 12 compiles the std::max and
//    std::clamp of Metric::operator() (and of a plain inlined copy of it) into compare-and-jump
//    sequences whose direction depends on the data (cos theta < 0 for about half of the
//    prototypes near a loop), so they mispredict.

template <int K>
inline float InlineMetric(float dist_sq, float c, float inv_mp) {
  for (int k = 0; k < K; ++k) {
    const float m = std::max(c, 0.0f);
    c = 2.0f * m * m - 1.0f;
  }
  return (1.0f - std::clamp(c, -1.0f, 1.0f)) + std::sqrt(dist_sq) * inv_mp;
}

// the same values, bit for bit (max(-0, +0) gives +0 where std::max gives -0; either squares
// to 0), without a data-dependent branch
template <int K>
inline float BranchFreeMetric(float dist_sq, float c, float inv_mp) {
  __m128 x = _mm_set_ss(c);
  const __m128 zero = _mm_setzero_ps(), one = _mm_set_ss(1.0f), two = _mm_set_ss(2.0f);
  for (int k = 0; k < K; ++k) {
    const __m128 m = _mm_max_ss(x, zero);
    x = _mm_sub_ss(_mm_mul_ss(_mm_mul_ss(two, m), m), one);
  }
  x = _mm_min_ss(_mm_max_ss(x, _mm_set_ss(-1.0f)), one);
  const __m128 root = _mm_sqrt_ss(_mm_set_ss(dist_sq));  // dist_sq >= 0: no errno path
  return _mm_cvtss_f32(_mm_add_ss(_mm_sub_ss(one, x), _mm_mul_ss(root, _mm_set_ss(inv_mp))));
}

class WhatIfGrid {
 public:
  WhatIfGrid(const std::vector<PrototypeMemory::RawSlot>& slots, const LearnerParams& p)
      : grid_(p.grid),
        voxel_(p.voxel),
        inv_voxel_(1.0 / p.voxel),
        predict_{Metric(p.mp, p.ma), p.mp, static_cast<float>(1.0 / p.mp), {}},
        merge_{
            Metric(p.mp_merge, p.ma_merge), p.mp_merge, static_cast<float>(1.0 / p.mp_merge), {}} {
    const double half = 0.5 * grid_ * voxel_;
    lo_ = Vec3(p.center_x, p.center_y, p.center_z) - Vec3::Constant(half);
    for (Bounded* b : {&predict_, &merge_})
      for (const auto& o : sticky::learning::MakeOffsetList(voxel_, b->mp)) {
        b->steps.push_back({o.dx, o.dy, o.dz,
                            o.dx + int64_t{grid_} * (o.dy + int64_t{grid_} * o.dz),
                            static_cast<float>(o.dk / b->mp)});
        reach_ = std::max({reach_, std::abs(o.dx), std::abs(o.dy), std::abs(o.dz)});
      }
    const size_t n = size_t(grid_) * grid_ * grid_;
    // linked lists over slots, as the engine
    heads_.assign(n, kNone);
    hot_.resize(slots.size());
    std::vector<uint32_t> voxel_of(slots.size(), kNone);
    for (uint32_t s = 0; s < slots.size(); ++s) {
      if (!slots[s].alive) continue;
      Hot& h = hot_[s];
      std::copy(slots[s].f, slots[s].f + 6, h.pu);
      int c[3];
      Coords(Vec3(h.pu[0], h.pu[1], h.pu[2]), c);
      const uint32_t v = uint32_t(c[0] + grid_ * (c[1] + grid_ * c[2]));
      voxel_of[s] = v;
      h.next = heads_[v];
      heads_[v] = s;
    }
    // contiguous, sorted by voxel then slot
    begin_.assign(n + 1, 0);
    for (uint32_t v : voxel_of)
      if (v != kNone) ++begin_[v + 1];
    for (size_t v = 0; v < n; ++v) begin_[v + 1] += begin_[v];
    csr_.resize(begin_[n]);
    std::vector<uint32_t> fill(begin_.begin(), begin_.end() - 1);
    for (uint32_t s = 0; s < slots.size(); ++s) {
      if (voxel_of[s] == kNone) continue;
      Packed& q = csr_[fill[voxel_of[s]]++];
      std::copy(hot_[s].pu, hot_[s].pu + 6, q.pu);
      q.slot = s;
    }
    // the same order as structure of arrays, padded for 4-wide loads past the last voxel
    for (auto& a : soa_) a.assign(csr_.size() + 4, 0.0f);
    soa_slot_.assign(csr_.size() + 4, kNone);
    for (size_t i = 0; i < csr_.size(); ++i) {
      for (int k = 0; k < 6; ++k) soa_[k][i] = csr_[i].pu[k];
      soa_slot_[i] = csr_[i].slot;
    }
  }

  // kMetric 0 the library's Metric (out of line), 1 inlined, 2 inlined and branch-free;
  // kSimd: 4 prototypes at a time (SSE, structure of arrays; implies contiguous, branch-free)
  template <int kMetric, bool kPrune, bool kContiguous, bool kSimd>
  SearchResult Search(const Vec3& p, const Vec3& u, Bounds bounds) const {
    return bounds == Bounds::kPredict ? Run<kMetric, kPrune, kContiguous, kSimd, 1>(p, u, predict_)
                                      : Run<kMetric, kPrune, kContiguous, kSimd, 2>(p, u, merge_);
  }

  // brute force over the contiguous copy with the branch-free metric (prediction bounds):
  // a fairer yardstick than PrototypeMemory::BruteForce, whose metric is out of line and
  // branchy and which reads each slot's liveness from the cold part
  template <bool kSimd>
  SearchResult Brute(const Vec3& p, const Vec3& u) const {
    const float qp[3] = {float(p.x()), float(p.y()), float(p.z())};
    const float qu[3] = {float(u.x()), float(u.y()), float(u.z())};
    const float inv_mp = predict_.inv_mp;
    float best = 1.0f;
    uint32_t best_slot = kNone;
    auto take = [&](float d, uint32_t slot) {
      if (d < best || (d == best && slot < best_slot)) {
        best = d;
        best_slot = slot;
      }
    };
    const uint32_t n = uint32_t(csr_.size());
    uint32_t i = 0;
    if constexpr (kSimd) {
      const __m128 one = _mm_set1_ps(1.0f);
      for (; i + 4 <= n; i += 4) {
        const __m128 dx = _mm_sub_ps(_mm_loadu_ps(&soa_[0][i]), _mm_set1_ps(qp[0]));
        const __m128 dy = _mm_sub_ps(_mm_loadu_ps(&soa_[1][i]), _mm_set1_ps(qp[1]));
        const __m128 dz = _mm_sub_ps(_mm_loadu_ps(&soa_[2][i]), _mm_set1_ps(qp[2]));
        __m128 c = _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_loadu_ps(&soa_[3][i]), _mm_set1_ps(qu[0])),
                                         _mm_mul_ps(_mm_loadu_ps(&soa_[4][i]), _mm_set1_ps(qu[1]))),
                              _mm_mul_ps(_mm_loadu_ps(&soa_[5][i]), _mm_set1_ps(qu[2])));
        const __m128 dsq =
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
        const __m128 m = _mm_max_ps(c, _mm_setzero_ps());
        c = _mm_sub_ps(_mm_mul_ps(_mm_mul_ps(_mm_set1_ps(2.0f), m), m), one);
        c = _mm_min_ps(_mm_max_ps(c, _mm_set1_ps(-1.0f)), one);
        const __m128 d =
            _mm_add_ps(_mm_sub_ps(one, c), _mm_mul_ps(_mm_sqrt_ps(dsq), _mm_set1_ps(inv_mp)));
        const int hits = _mm_movemask_ps(_mm_cmple_ps(d, _mm_set1_ps(best)));
        if (hits) {
          alignas(16) float lanes[4];
          _mm_store_ps(lanes, d);
          for (int l = 0; l < 4; ++l)
            if (hits >> l & 1) take(lanes[l], soa_slot_[i + l]);
        }
      }
    }
    for (; i < n; ++i) {
      const float* h = csr_[i].pu;
      const float dx = h[0] - qp[0], dy = h[1] - qp[1], dz = h[2] - qp[2];
      const float cosv = h[3] * qu[0] + h[4] * qu[1] + h[5] * qu[2];
      take(BranchFreeMetric<1>(dx * dx + dy * dy + dz * dz, cosv, inv_mp), csr_[i].slot);
    }
    SearchResult r;
    r.slot = best_slot;
    r.d = best;
    r.compared = int(n);
    return r;
  }

 private:
  struct Hot {
    float pu[6];
    uint32_t next;
  };
  struct Packed {
    float pu[6];
    uint32_t slot;
  };
  struct Step {
    int dx, dy, dz;
    int64_t delta;
    float dk_scaled;
  };
  struct Bounded {
    Metric metric;
    double mp;
    float inv_mp;
    std::vector<Step> steps;
  };

  void Coords(const Vec3& p, int c[3]) const {
    for (int k = 0; k < 3; ++k) {
      const double f = std::floor((p[k] - lo_[k]) * inv_voxel_);
      c[k] = static_cast<int>(std::clamp(f, 0.0, static_cast<double>(grid_ - 1)));
    }
  }

  template <int kMetric, bool kPrune, bool kContiguous, bool kSimd, int K>
  SearchResult Run(const Vec3& p, const Vec3& u, const Bounded& b) const {
    SearchResult r;
    int c[3];
    Coords(p, c);
    const int64_t base = c[0] + int64_t{grid_} * (c[1] + int64_t{grid_} * c[2]);
    const float qp[3] = {float(p.x()), float(p.y()), float(p.z())};
    const float qu[3] = {float(u.x()), float(u.y()), float(u.z())};
    // squared gap from the query point to the voxel at offset d along each axis, shrunk a
    // little so that rounding can only keep a voxel, never drop one
    constexpr int kMaxReach = 8;
    float gap2[3][2 * kMaxReach + 1] = {};
    const int reach = std::min(reach_, kMaxReach);
    if constexpr (kPrune) {
      for (int k = 0; k < 3; ++k) {
        const double f = p[k] - (lo_[k] + c[k] * voxel_);  // offset inside the voxel
        for (int d = -reach; d <= reach; ++d) {
          const double g = std::max({0.0, d * voxel_ - f, f - (d + 1) * voxel_});
          gap2[k][d + reach] = static_cast<float>(g * g * (1.0 - 1e-6));
        }
      }
    }
    const float mp2 = static_cast<float>(b.mp * b.mp);
    float best = 1.0f;
    float prune2 = mp2 * 1.0001f;  // (best * M_p)^2, padded
    uint32_t best_slot = kNone;
    int compared = 0;
    auto consider = [&](const float* h, uint32_t slot) {
      const float dx = h[0] - qp[0], dy = h[1] - qp[1], dz = h[2] - qp[2];
      const float cosv = h[3] * qu[0] + h[4] * qu[1] + h[5] * qu[2];
      const float dsq = dx * dx + dy * dy + dz * dz;
      float d;
      if constexpr (kMetric == 2)
        d = BranchFreeMetric<K>(dsq, cosv, b.inv_mp);
      else if constexpr (kMetric == 1)
        d = InlineMetric<K>(dsq, cosv, b.inv_mp);
      else
        d = b.metric(dsq, cosv);
      ++compared;
      if (d < best || (d == best && slot < best_slot)) {
        best = d;
        best_slot = slot;
        if constexpr (kPrune) prune2 = best * best * mp2 * 1.0001f;
      }
    };
    for (const Step& s : b.steps) {
      if (s.dk_scaled > best) break;
      ++r.voxels;
      const int x = c[0] + s.dx, y = c[1] + s.dy, z = c[2] + s.dz;
      if (unsigned(x) >= unsigned(grid_) || unsigned(y) >= unsigned(grid_) ||
          unsigned(z) >= unsigned(grid_))
        continue;
      if constexpr (kPrune) {
        if (gap2[0][s.dx + reach] + gap2[1][s.dy + reach] + gap2[2][s.dz + reach] > prune2)
          continue;
      }
      const size_t v = size_t(base + s.delta);
      if constexpr (kSimd) {
        const uint32_t b0 = begin_[v], e = begin_[v + 1];
        const __m128i end = _mm_set1_epi32(int(e));
        for (uint32_t i = b0; i < e; i += 4) {
          const __m128 dx = _mm_sub_ps(_mm_loadu_ps(&soa_[0][i]), _mm_set1_ps(qp[0]));
          const __m128 dy = _mm_sub_ps(_mm_loadu_ps(&soa_[1][i]), _mm_set1_ps(qp[1]));
          const __m128 dz = _mm_sub_ps(_mm_loadu_ps(&soa_[2][i]), _mm_set1_ps(qp[2]));
          __m128 c =
              _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_loadu_ps(&soa_[3][i]), _mm_set1_ps(qu[0])),
                                    _mm_mul_ps(_mm_loadu_ps(&soa_[4][i]), _mm_set1_ps(qu[1]))),
                         _mm_mul_ps(_mm_loadu_ps(&soa_[5][i]), _mm_set1_ps(qu[2])));
          const __m128 dsq =
              _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
          const __m128 one = _mm_set1_ps(1.0f);
          for (int k = 0; k < K; ++k) {
            const __m128 m = _mm_max_ps(c, _mm_setzero_ps());
            c = _mm_sub_ps(_mm_mul_ps(_mm_mul_ps(_mm_set1_ps(2.0f), m), m), one);
          }
          c = _mm_min_ps(_mm_max_ps(c, _mm_set1_ps(-1.0f)), one);
          __m128 d =
              _mm_add_ps(_mm_sub_ps(one, c), _mm_mul_ps(_mm_sqrt_ps(dsq), _mm_set1_ps(b.inv_mp)));
          // lanes past this voxel's run never win
          const __m128 valid = _mm_castsi128_ps(_mm_cmplt_epi32(
              _mm_add_epi32(_mm_set1_epi32(int(i)), _mm_set_epi32(3, 2, 1, 0)), end));
          d = _mm_or_ps(_mm_and_ps(valid, d), _mm_andnot_ps(valid, _mm_set1_ps(2.0f)));
          compared += int(std::min<uint32_t>(4, e - i));
          int hits = _mm_movemask_ps(_mm_cmple_ps(d, _mm_set1_ps(best)));
          if (hits) {
            alignas(16) float lanes[4];
            _mm_store_ps(lanes, d);
            for (int l = 0; l < 4; ++l) {
              if (!(hits >> l & 1)) continue;
              const uint32_t slot = soa_slot_[i + l];
              if (lanes[l] < best || (lanes[l] == best && slot < best_slot)) {
                best = lanes[l];
                best_slot = slot;
                if constexpr (kPrune) prune2 = best * best * mp2 * 1.0001f;
              }
            }
          }
        }
      } else if constexpr (kContiguous) {
        for (uint32_t i = begin_[v], e = begin_[v + 1]; i < e; ++i)
          consider(csr_[i].pu, csr_[i].slot);
      } else {
        for (uint32_t i = heads_[v]; i != kNone; i = hot_[i].next) consider(hot_[i].pu, i);
      }
    }
    r.slot = best_slot;
    r.d = best;
    r.compared = compared;
    return r;
  }

  int grid_;
  double voxel_, inv_voxel_;
  Vec3 lo_;
  int reach_ = 0;
  Bounded predict_, merge_;
  std::vector<uint32_t> heads_;
  std::vector<Hot> hot_;
  std::vector<uint32_t> begin_;
  std::vector<Packed> csr_;
  std::vector<float> soa_[6];
  std::vector<uint32_t> soa_slot_;
};

// ---------------------------------------------------------------------------------------------
// the shared setup: one memory, two query sets, the reference answers

struct Setup {
  LearnerParams params;
  std::unique_ptr<PrototypeMemory> memory;
  std::vector<PrototypeMemory::RawSlot> slots;
  std::unique_ptr<WhatIfGrid> whatif;
  // queries[0]: raw samples and the direction of the last raw step (the paper variant's query);
  // queries[1]: the improved learner's own query (tracker state p'_j and its incoming
  // direction), recorded while a copy of the learner ran on; both along the session's
  // continuation, in order (a live session's access pattern)
  std::vector<Query> queries[2];
  std::vector<Query> shuffled;  // queries[1] in random order
  std::vector<SearchResult> brute[2], full[2], brute_merge, full_merge;
};

const Setup& Get(int spread) {
  static std::unique_ptr<Setup> cache[3];
  auto& slot = cache[spread == 2 ? 2 : 1];
  if (slot) return *slot;
  auto s = std::make_unique<Setup>();
  const auto session = sticky::bench::DriftingSession(kSessionSamples, kSeed, double(spread));
  s->params.max_prototypes = static_cast<int>(kPrototypes);
  Learner learner(s->params);
  size_t next = 0;
  if (!sticky::bench::FillTo(learner, session, kPrototypes, &next)) {
    std::fprintf(stderr, "the session ended before the memory held %zu prototypes\n", kPrototypes);
    std::exit(1);
  }
  s->memory = std::make_unique<PrototypeMemory>(learner.Memory());
  s->slots = s->memory->ExportSlots();
  s->whatif = std::make_unique<WhatIfGrid>(s->slots, s->params);
  std::fprintf(stderr, "[memory] spread %d, improved learner after %zu samples: %s\n", spread, next,
               sticky::bench::Describe(*s->memory, s->params).c_str());
  for (size_t j = next; s->queries[1].size() < kQueries && j < session.size(); ++j) {
    learner.Observe(session[j]);
    const auto st = learner.Start();
    const Vec3 raw = session[j] - session[j - 1], tracked = st.p0 - st.p1;
    if (st.points < 2 || raw.norm() < 1e-6 || tracked.norm() < 1e-6) continue;
    s->queries[0].push_back({session[j], raw.normalized()});
    s->queries[1].push_back({st.p0, tracked.normalized()});
  }
  s->shuffled = s->queries[1];
  std::mt19937 rng(1);
  std::shuffle(s->shuffled.begin(), s->shuffled.end(), rng);
  for (int k = 0; k < 2; ++k)
    for (const Query& q : s->queries[k]) {
      s->brute[k].push_back(s->memory->BruteForce(q.p, q.u, Bounds::kPredict));
      s->full[k].push_back(s->memory->Search(q.p, q.u, Bounds::kPredict, 0));
    }
  for (const Query& q : s->queries[1]) {
    s->brute_merge.push_back(s->memory->BruteForce(q.p, q.u, Bounds::kMerge));
    s->full_merge.push_back(s->memory->Search(q.p, q.u, Bounds::kMerge, 0));
  }
  slot = std::move(s);
  return *slot;
}

double ThreadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * double(ts.tv_sec) + double(ts.tv_nsec);
}

bool Same(const SearchResult& a, const SearchResult& b) {
  return a.slot == b.slot && a.d == b.d;
}

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

// query set: 0 raw, 1 tracker, 2 tracker shuffled
const std::vector<Query>& Queries(const Setup& s, int64_t set) {
  return set == 2 ? s.shuffled : s.queries[set == 0 ? 0 : 1];
}
const char* SetName(int64_t set) {
  return set == 0 ? "raw queries" : set == 1 ? "tracker queries" : "tracker queries shuffled";
}
std::string Label(int spread, int64_t set) {
  return std::string(spread == 2 ? "wide, " : "compact, ") + SetName(set);
}

// ---------------------------------------------------------------------------------------------

// Args: spread, query set, bounds (0 predict, 1 merge)
void BM_Voxel(benchmark::State& state) {
  const int spread = int(state.range(0));
  const Setup& s = Get(spread);
  const int64_t set = state.range(1);
  const Bounds bounds = state.range(2) == 0 ? Bounds::kPredict : Bounds::kMerge;
  const auto& qs = Queries(s, set);
  size_t i = 0;
  for (auto _ : state) {
    const Query& q = qs[i];
    benchmark::DoNotOptimize(s.memory->Search(q.p, q.u, bounds, 0));
    if (++i == qs.size()) i = 0;
  }
  const int k = set == 0 ? 0 : 1;
  const auto& full = bounds == Bounds::kPredict ? s.full[k] : s.full_merge;
  const auto& brute = bounds == Bounds::kPredict ? s.brute[k] : s.brute_merge;
  size_t agree = 0, found = 0;
  double compared = 0.0, voxels = 0.0, d = 0.0;
  for (size_t j = 0; j < full.size(); ++j) {
    agree += Same(full[j], brute[j]);
    found += brute[j].Found();
    compared += full[j].compared;
    voxels += full[j].voxels;
    if (brute[j].Found()) d += brute[j].d;
  }
  const double n = static_cast<double>(full.size());
  state.counters["agree"] = double(agree) / n;
  state.counters["found"] = double(found) / n;
  state.counters["d_mean"] = found ? d / double(found) : 0.0;
  state.counters["compared"] = compared / n;
  state.counters["voxels"] = voxels / n;
  state.SetLabel(Label(spread, set) + (bounds == Bounds::kPredict ? "" : ", merge bounds"));
}

// Args: spread
void BM_Brute(benchmark::State& state) {
  const int spread = int(state.range(0));
  const Setup& s = Get(spread);
  const auto& qs = s.queries[1];
  size_t i = 0;
  for (auto _ : state) {
    const Query& q = qs[i];
    benchmark::DoNotOptimize(s.memory->BruteForce(q.p, q.u, Bounds::kPredict));
    if (++i == qs.size()) i = 0;
  }
  state.counters["compared"] = static_cast<double>(s.brute[1][0].compared);
  state.SetLabel(Label(spread, 1));
}

// Args: spread, query set, lambda x 100, shrinking ball (1) or fixed ball (0), leaf size
void BM_KdTree(benchmark::State& state) {
  const int spread = int(state.range(0));
  const Setup& s = Get(spread);
  const int64_t set = state.range(1);
  const double lambda = static_cast<double>(state.range(2)) / 100.0;
  const bool shrink = state.range(3) != 0;
  const KdSearch kd(s.slots, s.params, lambda, shrink, static_cast<size_t>(state.range(4)));
  const auto& qs = Queries(s, set);
  size_t i = 0;
  for (auto _ : state) {
    const Query& q = qs[i];
    benchmark::DoNotOptimize(kd.Search(q.p, q.u));
    if (++i == qs.size()) i = 0;
  }
  const int k = set == 0 ? 0 : 1;
  size_t agree = 0;
  double compared = 0.0;
  for (size_t j = 0; j < s.queries[k].size(); ++j) {
    const SearchResult r = kd.Search(s.queries[k][j].p, s.queries[k][j].u);
    agree += Same(r, s.brute[k][j]);
    compared += r.compared;
  }
  const double n = static_cast<double>(s.queries[k].size());
  state.counters["agree"] = double(agree) / n;
  state.counters["compared"] = compared / n;
  state.counters["build_ms"] = kd.build_ms();
  state.counters["B/proto"] = double(kd.bytes()) / double(s.memory->Size());
  state.SetLabel(Label(spread, set) + (shrink ? ", shrinking ball" : ", fixed ball"));
}

// Args: spread, query set, variant (bit 0 inline metric, bit 3 branch-free too, bit 1 point
// pruning, bit 2 contiguous, bit 4 four at a time with SSE), bounds (0 predict, 1 merge)
template <int kVariant>
SearchResult WhatIf(const WhatIfGrid& g, const Query& q, Bounds b) {
  constexpr int metric = (kVariant & 8) ? 2 : (kVariant & 1) ? 1 : 0;
  return g.Search<metric, (kVariant & 2) != 0, (kVariant & 4) != 0, (kVariant & 16) != 0>(q.p, q.u,
                                                                                          b);
}
using WhatIfFn = SearchResult (*)(const WhatIfGrid&, const Query&, Bounds);
WhatIfFn WhatIfVariant(int v) {
  switch (v) {
    case 0:
      return WhatIf<0>;
    case 1:
      return WhatIf<1>;
    case 3:
      return WhatIf<3>;
    case 9:
      return WhatIf<9>;
    case 11:
      return WhatIf<11>;
    case 13:
      return WhatIf<13>;
    case 15:
      return WhatIf<15>;
    case 29:
      return WhatIf<29>;
    case 31:
      return WhatIf<31>;
    default:
      return nullptr;
  }
}
std::string WhatIfName(int v) {
  std::string n = (v & 8)   ? "branch-free inline metric"
                  : (v & 1) ? "inline metric"
                            : "library metric";
  n += (v & 2) ? " + point pruning" : "";
  n += (v & 4) ? " + contiguous" : " (linked lists)";
  n += (v & 16) ? " + SSE x4" : "";
  return n;
}
constexpr int kAllChanges = 15;  // the three cheap changes
constexpr int kAllAndSimd = 31;

void BM_WhatIf(benchmark::State& state) {
  const int spread = int(state.range(0));
  const Setup& s = Get(spread);
  const int64_t set = state.range(1);
  const int variant = int(state.range(2));
  const Bounds bounds = state.range(3) == 0 ? Bounds::kPredict : Bounds::kMerge;
  const WhatIfFn fn = WhatIfVariant(variant);
  if (!fn) {
    state.SkipWithError("no such variant");
    return;
  }
  const auto& qs = Queries(s, set);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fn(*s.whatif, qs[i], bounds));
    if (++i == qs.size()) i = 0;
  }
  const int k = set == 0 ? 0 : 1;
  const auto& brute = bounds == Bounds::kPredict ? s.brute[k] : s.brute_merge;
  size_t agree = 0;
  double compared = 0.0, voxels = 0.0;
  for (size_t j = 0; j < s.queries[k].size(); ++j) {
    const SearchResult r = fn(*s.whatif, s.queries[k][j], bounds);
    agree += Same(r, brute[j]);
    compared += r.compared;
    voxels += r.voxels;
  }
  const double n = static_cast<double>(s.queries[k].size());
  state.counters["agree"] = double(agree) / n;
  state.counters["compared"] = compared / n;
  state.counters["voxels"] = voxels / n;
  state.SetLabel(Label(spread, set) + ", " + WhatIfName(variant) +
                 (bounds == Bounds::kPredict ? "" : ", merge bounds"));
}

// The searches side by side in one run: passes over all queries, interleaved, median pass
// (ns per query, this thread's CPU time, so that other processes sharing the two cores do not
// count) and the ratios. Besides PrototypeMemory::BruteForce, two faster brute forces on the
// what-if copy (branch-free scalar, and SSE) show how much of the ratio is the grid's own.
// Args: spread, query set.
void BM_Speedup(benchmark::State& state) {
  const int spread = int(state.range(0));
  const Setup& s = Get(spread);
  const int64_t set = state.range(1);
  const auto& qs = Queries(s, set);
  const KdSearch kd(s.slots, s.params, kBestLambda, true, 10);
  const WhatIfFn best = WhatIfVariant(kAllChanges), simd = WhatIfVariant(kAllAndSimd);
  std::vector<double> voxel, brute, tree, whatif, whatif_simd, brute_bf, brute_simd;
  auto pass = [&](auto&& fn) {
    const double t0 = ThreadCpuNs();
    for (const Query& q : qs) benchmark::DoNotOptimize(fn(q));
    return (ThreadCpuNs() - t0) / double(qs.size());
  };
  for (auto _ : state) {
    voxel.push_back(
        pass([&](const Query& q) { return s.memory->Search(q.p, q.u, Bounds::kPredict, 0); }));
    brute.push_back(
        pass([&](const Query& q) { return s.memory->BruteForce(q.p, q.u, Bounds::kPredict); }));
    tree.push_back(pass([&](const Query& q) { return kd.Search(q.p, q.u); }));
    whatif.push_back(pass([&](const Query& q) { return best(*s.whatif, q, Bounds::kPredict); }));
    whatif_simd.push_back(
        pass([&](const Query& q) { return simd(*s.whatif, q, Bounds::kPredict); }));
    brute_bf.push_back(pass([&](const Query& q) { return s.whatif->Brute<false>(q.p, q.u); }));
    brute_simd.push_back(pass([&](const Query& q) { return s.whatif->Brute<true>(q.p, q.u); }));
  }
  // the faster brute forces must agree too
  const int k = set == 0 ? 0 : 1;
  size_t agree_bf = 0, agree_simd = 0;
  for (size_t j = 0; j < s.queries[k].size(); ++j) {
    agree_bf += Same(s.whatif->Brute<false>(s.queries[k][j].p, s.queries[k][j].u), s.brute[k][j]);
    agree_simd += Same(s.whatif->Brute<true>(s.queries[k][j].p, s.queries[k][j].u), s.brute[k][j]);
  }
  state.counters["agree_bf"] = double(agree_bf) / double(s.queries[k].size());
  state.counters["agree_bsimd"] = double(agree_simd) / double(s.queries[k].size());
  const double bf = Quantile(brute_bf, 0.5), bs = Quantile(brute_simd, 0.5);
  state.counters["brute_bf_ns"] = bf;
  state.counters["brute_simd_ns"] = bs;
  const double v = Quantile(voxel, 0.5), b = Quantile(brute, 0.5), t = Quantile(tree, 0.5),
               w = Quantile(whatif, 0.5), ws = Quantile(whatif_simd, 0.5);
  state.counters["voxel_ns"] = v;
  state.counters["brute_ns"] = b;
  state.counters["kd_ns"] = t;
  state.counters["whatif_ns"] = w;
  state.counters["simd_ns"] = ws;
  state.counters["brute/voxel"] = b / v;
  state.counters["brute/kd"] = b / t;
  state.counters["brute/whatif"] = b / w;
  state.counters["brute/simd"] = b / ws;
  state.counters["bf/whatif"] = bf / w;
  state.counters["bsimd/simd"] = bs / ws;
  state.counters["bf/voxel"] = bf / v;
  state.SetLabel(Label(spread, set));
}

// Args: spread, query set, search budget in voxels (0 = unlimited). Agreement of the slot
// with the unlimited search, over all queries and over those the full search matched.
void BM_Budget(benchmark::State& state) {
  const int spread = int(state.range(0));
  const Setup& s = Get(spread);
  const int k = state.range(1) == 0 ? 0 : 1;
  const int budget = static_cast<int>(state.range(2));
  const auto& qs = s.queries[k];
  size_t i = 0;
  for (auto _ : state) {
    const Query& q = qs[i];
    benchmark::DoNotOptimize(s.memory->Search(q.p, q.u, Bounds::kPredict, budget));
    if (++i == qs.size()) i = 0;
  }
  size_t agree = 0, agree_found = 0, found = 0, cut = 0, found_cut = 0;
  for (size_t j = 0; j < qs.size(); ++j) {
    const SearchResult r = s.memory->Search(qs[j].p, qs[j].u, Bounds::kPredict, budget);
    const bool same = r.slot == s.full[k][j].slot;
    agree += same;
    cut += r.cut;
    if (s.full[k][j].Found()) {
      ++found;
      agree_found += same;
    }
    found_cut += r.Found();
  }
  const double n = static_cast<double>(qs.size());
  state.counters["agree"] = double(agree) / n;
  state.counters["agree_found"] = found ? double(agree_found) / double(found) : 0.0;
  state.counters["cut"] = double(cut) / n;
  state.counters["found"] = double(found_cut) / n;
  state.SetLabel(Label(spread, k));
}

// Cold cache: before each query 64 MB are streamed through the caches (L2 is 1 MB per core
// here; L3 32 MB per CCD on this CPU family); only the query is timed. Compact memory,
// tracker queries. Arg: 0 voxel, 1 k-d tree, 2 brute force, 3 what-if (the three cheap
// changes), 4 what-if with SSE.
void BM_Cold(benchmark::State& state) {
  const Setup& s = Get(1);
  static std::vector<uint64_t> evict(64u << 17, 1);  // 64 MB
  const KdSearch kd(s.slots, s.params, kBestLambda, true, 10);
  const int method = static_cast<int>(state.range(0));
  const WhatIfFn best = WhatIfVariant(kAllChanges), simd = WhatIfVariant(kAllAndSimd);
  std::vector<double> us;
  size_t i = 0;
  uint64_t sink = 0;
  for (auto _ : state) {
    for (size_t k = 0; k < evict.size(); k += 8) sink += evict[k]++;
    benchmark::DoNotOptimize(sink);
    benchmark::ClobberMemory();
    const Query& q = s.queries[1][(i++ * 25) % s.queries[1].size()];
    const auto t0 = Clock::now();
    SearchResult r;
    if (method == 0)
      r = s.memory->Search(q.p, q.u, Bounds::kPredict, 0);
    else if (method == 1)
      r = kd.Search(q.p, q.u);
    else if (method == 2)
      r = s.memory->BruteForce(q.p, q.u, Bounds::kPredict);
    else if (method == 3)
      r = best(*s.whatif, q, Bounds::kPredict);
    else
      r = simd(*s.whatif, q, Bounds::kPredict);
    benchmark::DoNotOptimize(r);
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    state.SetIterationTime(t);
    us.push_back(t * 1e6);
  }
  state.counters["us_med"] = Quantile(us, 0.5);
  state.counters["us_p90"] = Quantile(us, 0.9);
  state.counters["us_mean"] = Mean(us);
  static const char* names[5] = {"voxel", "k-d tree", "brute force", "what-if voxel",
                                 "what-if voxel + SSE"};
  state.SetLabel(names[std::clamp(method, 0, 4)]);
}

constexpr double kMin = 0.25;  // seconds per benchmark (keeps the whole run near a minute)

// spread, query set, bounds
BENCHMARK(BM_Voxel)
    ->ArgNames({"spread", "set", "merge"})
    ->Args({1, 1, 0})
    ->Args({1, 0, 0})
    ->Args({1, 2, 0})
    ->Args({1, 1, 1})
    ->Args({2, 1, 0})
    ->Args({2, 0, 0})
    ->Args({2, 1, 1})
    ->MinTime(kMin)
    ->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Brute)->ArgName("spread")->Arg(1)->Arg(2)->MinTime(kMin)->Unit(
    benchmark::kMicrosecond);
// spread, query set, lambda x 100, shrink, leaf
BENCHMARK(BM_KdTree)
    ->ArgNames({"spread", "set", "lambda100", "shrink", "leaf"})
    ->ArgsProduct({{1}, {1}, {25, 50, 100, 200}, {0, 1}, {10}})
    ->Args({1, 1, 50, 1, 4})
    ->Args({1, 1, 50, 1, 16})
    ->Args({1, 0, 50, 1, 10})
    ->Args({1, 2, 50, 1, 10})
    ->Args({2, 1, 50, 1, 10})
    ->Args({2, 0, 50, 1, 10})
    ->MinTime(kMin)
    ->Unit(benchmark::kNanosecond);
// spread, query set, variant, bounds
BENCHMARK(BM_WhatIf)
    ->ArgNames({"spread", "set", "variant", "merge"})
    ->ArgsProduct({{1}, {1}, {0, 1, 9, 3, 11, 13, 15, 29, 31}, {0, 1}})
    ->Args({1, 0, 15, 0})
    ->Args({1, 2, 15, 0})
    ->Args({2, 1, 15, 0})
    ->Args({2, 1, 15, 1})
    ->Args({1, 0, 31, 0})
    ->Args({2, 1, 31, 0})
    ->Args({2, 1, 31, 1})
    ->MinTime(kMin)
    ->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Speedup)
    ->ArgNames({"spread", "set"})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Args({1, 2})
    ->Args({2, 1})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Budget)
    ->ArgNames({"spread", "set", "budget"})
    ->ArgsProduct({{1}, {1, 0}, {1, 8, 16, 27, 64, 128, 0}})
    ->ArgsProduct({{2}, {1}, {1, 8, 16, 27, 64, 128, 0}})
    ->MinTime(0.1)
    ->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Cold)->ArgName("method")->DenseRange(0, 4)->UseManualTime()->Iterations(100)->Unit(
    benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
