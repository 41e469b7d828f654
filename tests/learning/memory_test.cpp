// The voxel array and its nearest-first search (EQUATIONS.md section 4), the metric of
// eqs 8-11 (section 3) and the deletion heap (section 6).
#include "sticky/learning/memory.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eigen_matchers.h"

namespace sticky::learning {
namespace {

using sticky::testing::IsNear;

constexpr double kPi = 3.14159265358979323846;

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Vec3 v(n(rng), n(rng), n(rng));
    if (v.norm() > 1e-3) return v.normalized();
  }
}

// u turned away from itself by angle about a random orthogonal axis
Vec3 Turn(const Vec3& u, double angle, std::mt19937_64& rng) {
  const Vec3 axis = u.cross(RandomUnit(rng)).normalized();
  return Eigen::AngleAxisd(angle, axis) * u;
}

// the cube of the default parameters: centre (0, 0.4, 0.6), side 2 m
const Vec3 kMin(-1.0, -0.6, -0.4), kMax(1.0, 1.4, 1.6);

TEST(OffsetList, CountsOfSection4) {
  const auto predict = MakeOffsetList(0.04, 0.15);
  const auto merge = MakeOffsetList(0.04, 0.02);
  EXPECT_EQ(predict.size(), 613u);
  EXPECT_EQ(merge.size(), 27u);
  for (const auto* list : {&predict, &merge}) {
    ASSERT_FALSE(list->empty());
    const VoxelOffset& first = list->front();
    EXPECT_EQ(std::tie(first.dx, first.dy, first.dz), std::make_tuple(0, 0, 0));
    EXPECT_EQ(first.dk, 0.0);
    for (size_t i = 1; i < list->size(); ++i) EXPECT_LE((*list)[i - 1].dk, (*list)[i].dk) << i;
  }
  // with 4 cm voxels, the 27 neighbours touch (d_k = 0); the list within 2 cm is exactly them
  for (const auto& o : merge) {
    EXPECT_LE(std::max({std::abs(o.dx), std::abs(o.dy), std::abs(o.dz)}), 1);
    EXPECT_EQ(o.dk, 0.0);
  }
}

// the minimum distance between the unit voxels at 0 and at d, along one axis
double Gap(int d) {
  return std::max(std::abs(d) - 1, 0);
}

TEST(OffsetList, EntriesAreTheVoxelsWithinTheBound) {
  for (const auto& [voxel, bound] : {std::pair{0.04, 0.15}, std::pair{0.04, 0.02},
                                     std::pair{0.05, 0.15}, std::pair{0.03, 0.1}}) {
    SCOPED_TRACE(bound);
    const auto list = MakeOffsetList(voxel, bound);
    std::map<std::tuple<int, int, int>, double> listed;
    for (const auto& o : list) {
      EXPECT_TRUE(listed.emplace(std::make_tuple(o.dx, o.dy, o.dz), o.dk).second) << "twice";
      EXPECT_LE(o.dk, bound + 1e-12);
    }
    // every voxel whose nearest point is within the bound is listed, with that distance
    size_t within = 0;
    for (int dz = -12; dz <= 12; ++dz)
      for (int dy = -12; dy <= 12; ++dy)
        for (int dx = -12; dx <= 12; ++dx) {
          const double dk =
              voxel * std::sqrt(Gap(dx) * Gap(dx) + Gap(dy) * Gap(dy) + Gap(dz) * Gap(dz));
          const auto it = listed.find({dx, dy, dz});
          if (dk <= bound * (1.0 + 1e-12)) {  // a voxel exactly at the bound is in
            ++within;
            ASSERT_NE(it, listed.end()) << dx << " " << dy << " " << dz;
            EXPECT_NEAR(it->second, dk, 1e-15);
            // and its mirror image
            EXPECT_TRUE(listed.count({-dx, -dy, -dz}));
          } else {
            EXPECT_EQ(it, listed.end()) << dx << " " << dy << " " << dz;
          }
        }
    EXPECT_EQ(within, list.size());
  }
}

TEST(Memory, EmptyGridHas125000Heads) {
  const LearnerParams p;
  const PrototypeMemory m(p);
  EXPECT_EQ(m.GridHeads(), 125000u);
  EXPECT_EQ(m.Size(), 0u);
  EXPECT_EQ(m.HeapTop(), kNone);
  EXPECT_EQ(m.PredictOffsets().size(), 613u);
  EXPECT_EQ(m.MergeOffsets().size(), 27u);
  // 0.5 MB of 4-byte heads, plus a little
  EXPECT_GE(m.MemoryBytes(), 500000u);
  EXPECT_LT(m.MemoryBytes(), 700000u);
  EXPECT_TRUE(m.CheckInvariants());
  const SearchResult r = m.Search(Vec3(0, 0.4, 0.6), Vec3::UnitX(), Bounds::kPredict, 0);
  EXPECT_FALSE(r.Found());
  EXPECT_FALSE(r.cut);
}

// d of eqs 8-11 computed directly
double Eq8(double dist, double theta, double mp, double ma) {
  return 1.0 - std::cos(std::min(kPi, 0.5 * kPi * theta / ma)) + dist / mp;
}

TEST(Metric, BoundsGiveDistanceOne) {
  for (const auto& [mp, ma] : {std::pair{0.15, kPi / 4}, std::pair{0.02, kPi / 8},
                               std::pair{0.15, 0.6}, std::pair{0.1, kPi / 2}}) {
    SCOPED_TRACE(ma);
    const Metric m(mp, ma);
    EXPECT_EQ(m.MatchBound(), mp);
    // equal positions, theta = M_a
    EXPECT_NEAR(m(0.0f, static_cast<float>(std::cos(ma))), 1.0f, 1e-6);
    // equal directions, |dp| = M_p
    EXPECT_NEAR(m(static_cast<float>(mp * mp), 1.0f), 1.0f, 1e-6);
    EXPECT_NEAR(m(0.0f, 1.0f), 0.0f, 1e-7);
    // half of each bound
    EXPECT_NEAR(m(static_cast<float>(0.25 * mp * mp), static_cast<float>(std::cos(0.5 * ma))),
                Eq8(0.5 * mp, 0.5 * ma, mp, ma), 1e-6);
    // from 2 M_a on, the angular term saturates at 2 (theta' = pi)
    for (double theta : {2 * ma, 2.5 * ma, kPi - 0.01, kPi}) {
      if (theta < 2 * ma - 1e-12 || theta > kPi) continue;
      EXPECT_NEAR(m(0.0f, static_cast<float>(std::cos(theta))), 2.0f, 1e-5) << theta;
    }
  }
}

TEST(Metric, MatchesEq8OnRandomPairs) {
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> ang(0.0, kPi), dist(0.0, 0.3);
  for (const auto& [mp, ma] : {std::pair{0.15, kPi / 4}, std::pair{0.02, kPi / 8},
                               std::pair{0.15, 0.6}, std::pair{0.05, kPi / 16}}) {
    const Metric m(mp, ma);
    for (int i = 0; i < 20000; ++i) {
      const double theta = ang(rng), r = dist(rng) * mp / 0.15;
      const float got = m(static_cast<float>(r * r), static_cast<float>(std::cos(theta)));
      // float arithmetic: the angular term is good to a few 1e-7, more where acos is steep
      ASSERT_NEAR(got, Eq8(r, theta, mp, ma), 2e-5 * (1.0 + 0.5 * kPi / ma)) << theta << " " << r;
    }
  }
}

// a memory filled with prototypes on random noisy loops, some leaving the cube
struct Filled {
  std::vector<Prototype> protos;  // every prototype offered
  std::vector<uint32_t> slots;    // its slot, or kNone
};

Filled FillLoops(PrototypeMemory& m, std::mt19937_64& rng, int loops, int per_loop) {
  Filled f;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.002);
  uint64_t clock = 0;
  for (int l = 0; l < loops; ++l) {
    // a centre anywhere in the cube or up to 10 cm beyond a face, 5 to 30 cm radius
    Vec3 c;
    for (int k = 0; k < 3; ++k) c[k] = kMin[k] - 0.1 + (kMax[k] - kMin[k] + 0.2) * u01(rng);
    const double r = 0.05 + 0.25 * u01(rng);
    const Vec3 e1 = RandomUnit(rng), e2 = e1.cross(RandomUnit(rng)).normalized();
    std::vector<Vec3> pts;
    for (int k = 0; k < per_loop + 2; ++k) {
      const double t = 2 * kPi * k / 60.0;
      pts.push_back(c + r * (std::cos(t) * e1 + std::sin(t) * e2) +
                    Vec3(noise(rng), noise(rng), noise(rng)));
    }
    for (int k = 1; k + 1 < static_cast<int>(pts.size()); ++k) {
      const auto P = MakePrototype(pts[k - 1], pts[k], pts[k + 1]);
      if (!P) continue;
      f.protos.push_back(*P);
      f.slots.push_back(m.Insert(*P, clock++));
    }
  }
  return f;
}

// a query: near a stored prototype, uniform over (and beyond) the cube, or near a face
std::pair<Vec3, Vec3> RandomQuery(const Filled& f, std::mt19937_64& rng, int kind, double near,
                                  double turn) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  if (kind == 0) {
    const Prototype& P = f.protos[static_cast<size_t>(u01(rng) * f.protos.size())];
    const Vec3 p = P.p + near * Vec3(n(rng), n(rng), n(rng));
    return {p, Turn(P.VIn().normalized(), std::abs(n(rng)) * turn, rng)};
  }
  Vec3 p;
  for (int k = 0; k < 3; ++k) p[k] = kMin[k] - 0.3 + (kMax[k] - kMin[k] + 0.6) * u01(rng);
  if (kind == 2) {
    // onto a random face, then up to 12 cm to either side of it
    const int axis = static_cast<int>(u01(rng) * 3) % 3;
    p[axis] = (u01(rng) < 0.5 ? kMin[axis] : kMax[axis]) + 0.12 * (2 * u01(rng) - 1);
  }
  return {p, RandomUnit(rng)};
}

TEST(Memory, VoxelSearchEqualsBruteForce) {
  const LearnerParams params;
  PrototypeMemory m(params);
  std::mt19937_64 rng(61);
  const Filled f = FillLoops(m, rng, 60, 90);
  size_t inserted = 0, outside = 0;
  for (size_t i = 0; i < f.protos.size(); ++i) {
    if (f.slots[i] == kNone) {
      ++outside;
      EXPECT_FALSE(m.Inside(f.protos[i].p));
    } else {
      ++inserted;
      EXPECT_TRUE(m.Inside(f.protos[i].p));
    }
  }
  ASSERT_EQ(m.Size(), inserted);
  ASSERT_GT(inserted, 3000u);
  ASSERT_GT(outside, 50u);  // some loops leave the cube
  ASSERT_TRUE(m.CheckInvariants());

  for (const Bounds bounds : {Bounds::kPredict, Bounds::kMerge}) {
    const bool predict = bounds == Bounds::kPredict;
    const double near = predict ? 0.05 : 0.008, turn = predict ? 0.5 : 0.15;
    size_t found[3] = {0, 0, 0}, outside_found = 0, total[3] = {0, 0, 0};
    for (int i = 0; i < 6000; ++i) {
      const int kind = i % 3;
      const auto [p, u] = RandomQuery(f, rng, kind, near, turn);
      const SearchResult fast = m.Search(p, u, bounds, 0);
      const SearchResult brute = m.BruteForce(p, u, bounds);
      ASSERT_EQ(fast.slot, brute.slot) << "query " << i << " at " << p.transpose();
      ASSERT_EQ(fast.d, brute.d) << "query " << i;
      EXPECT_FALSE(fast.cut);
      EXPECT_EQ(brute.compared, static_cast<int>(m.Size()));
      // the voxel search looks at a small part of memory
      EXPECT_LE(fast.voxels, static_cast<int>(bounds == Bounds::kPredict ? 613 : 27));
      if (fast.Found()) {
        ++found[kind];
        EXPECT_LE(fast.d, 1.0f);
        if (!m.Inside(p)) ++outside_found;
      }
      ++total[kind];
    }
    // the comparison means something: many queries find a prototype, some from outside
    EXPECT_GT(found[0], total[0] / 2) << static_cast<int>(bounds);
    if (predict) {
      EXPECT_GT(found[1] + found[2], 20u);
      EXPECT_GT(outside_found, 5u);
    }
  }
}

TEST(Memory, SearchFindsAStoredPrototypeAtDistanceZero) {
  const LearnerParams params;
  PrototypeMemory m(params);
  std::mt19937_64 rng(62);
  const Filled f = FillLoops(m, rng, 20, 60);
  for (size_t i = 0; i < f.protos.size(); i += 7) {
    if (f.slots[i] == kNone) continue;
    const Prototype& P = f.protos[i];
    // the stored position and incoming direction, rounded as the memory stores them
    const StoredPrototype s = m.Get(f.slots[i]);
    const SearchResult r = m.Search(s.proto.p, P.VIn().normalized(), Bounds::kMerge, 0);
    ASSERT_TRUE(r.Found());
    EXPECT_LT(r.d, 1e-5f);
    EXPECT_EQ(s.proto.p, P.p.cast<float>().cast<double>());
    EXPECT_THAT(s.proto.v, IsNear(P.v, 1e-8));
    EXPECT_NEAR(s.proto.a, P.a, 1e-6 * P.a);
    EXPECT_LT(s.proto.T.angularDistance(P.T), 1e-6);
  }
}

TEST(Memory, BudgetedSearchAgreementGrowsWithBudget) {
  const LearnerParams params;
  PrototypeMemory m(params);
  std::mt19937_64 rng(63);
  const Filled f = FillLoops(m, rng, 80, 120);
  const int budgets[] = {1, 8, 16, 27, 64, 0};
  size_t agree[6] = {}, cut[6] = {};
  const int queries = 4000;
  for (int i = 0; i < queries; ++i) {
    const auto [p, u] = RandomQuery(f, rng, 0, 0.04, 0.5);
    const SearchResult full = m.Search(p, u, Bounds::kPredict, 0);
    bool agreed_before = false;
    for (int b = 0; b < 6; ++b) {
      const SearchResult r = m.Search(p, u, Bounds::kPredict, budgets[b]);
      const bool same = r.slot == full.slot;
      if (same) {
        EXPECT_EQ(r.d, full.d);
        ++agree[b];
      }
      // a query answered right by a smaller budget stays answered right by a larger one
      if (agreed_before) {
        EXPECT_TRUE(same) << "budget " << budgets[b];
      }
      agreed_before = same;
      if (budgets[b] > 0) {
        EXPECT_LE(r.voxels, budgets[b]);
      }
      if (r.cut) ++cut[b];
      // a search that was not cut is the full search
      if (!r.cut) {
        EXPECT_EQ(r.slot, full.slot);
      }
    }
  }
  // measured here: 37%, 55%, 67%, 79%, 92%, 100% (queries up to 7 cm off the loops, so
  // the best match is often a few voxels away)
  for (int b = 1; b < 6; ++b) EXPECT_GT(agree[b], agree[b - 1]) << budgets[b];
  EXPECT_EQ(agree[5], static_cast<size_t>(queries));
  EXPECT_EQ(cut[5], 0u);
  // a single voxel misses often (EQUATIONS.md 9.7 measured 41% in a drifting session)
  EXPECT_LT(agree[0], static_cast<size_t>(0.5 * queries));
  EXPECT_GT(agree[3], static_cast<size_t>(0.7 * queries));
  // one voxel never ends a search by itself (its 26 neighbours also touch the query's voxel)
  EXPECT_EQ(cut[0], static_cast<size_t>(queries));
  EXPECT_GT(cut[0], cut[3]);
}

TEST(Memory, TiesGoToTheLowerSlot) {
  const LearnerParams params;
  PrototypeMemory m(params);
  const Prototype P =
      *MakePrototype(Vec3(0.1, 0.3, 0.4), Vec3(0.11, 0.3, 0.4), Vec3(0.12, 0.31, 0.4));
  const uint32_t a = m.Insert(P, 5), b = m.Insert(P, 3);
  ASSERT_NE(a, kNone);
  ASSERT_NE(b, kNone);
  ASSERT_NE(a, b);
  for (const Vec3& q : {P.p, Vec3(P.p + Vec3(0.05, 0.0, 0.0))}) {
    const SearchResult s = m.Search(q, P.VIn().normalized(), Bounds::kPredict, 0);
    EXPECT_EQ(s.slot, std::min(a, b));
    EXPECT_EQ(m.BruteForce(q, P.VIn().normalized(), Bounds::kPredict).slot, std::min(a, b));
  }
  // the heap top is the smaller deletion index
  EXPECT_EQ(m.HeapTop(), b);
}

TEST(Memory, MatchDirectionIsIncomingOrLiteralOutgoing) {
  // a 90 degree corner: incoming +x, outgoing +y
  const Prototype P =
      *MakePrototype(Vec3(0.0, 0.4, 0.6), Vec3(0.02, 0.4, 0.6), Vec3(0.02, 0.42, 0.6));
  for (const bool literal : {false, true}) {
    LearnerParams params;
    params.literal_match = literal;
    PrototypeMemory m(params);
    ASSERT_NE(m.Insert(P, 0), kNone);
    const SearchResult in = m.Search(P.p, Vec3::UnitX(), Bounds::kPredict, 0);
    const SearchResult out = m.Search(P.p, Vec3::UnitY(), Bounds::kPredict, 0);
    // the matching direction scores 0; the other one is M_a * 2 away: d = 2
    EXPECT_EQ(in.Found(), !literal);
    EXPECT_EQ(out.Found(), literal);
    EXPECT_NEAR((literal ? out : in).d, 0.0f, 1e-6);
  }
}

TEST(Memory, InsideAndInsertOutsideTheCube) {
  const LearnerParams params;
  PrototypeMemory m(params);
  auto proto_at = [](const Vec3& p) {
    return *MakePrototype(p - Vec3(0.01, 0, 0), p, p + Vec3(0.01, 0.001, 0));
  };
  const Vec3 centre(0.0, 0.4, 0.6);
  EXPECT_TRUE(m.Inside(centre));
  EXPECT_TRUE(m.Inside(kMin));  // the low faces belong to the cube, the high ones do not
  EXPECT_FALSE(m.Inside(kMax));
  for (int axis = 0; axis < 3; ++axis)
    for (const double side : {-1.0, 1.0}) {
      Vec3 in = centre, out = centre;
      const double face = side < 0 ? kMin[axis] : kMax[axis];
      in[axis] = face - side * 1e-6;
      out[axis] = face + side * 1e-6;
      EXPECT_TRUE(m.Inside(in)) << axis << side;
      EXPECT_FALSE(m.Inside(out)) << axis << side;
      Vec3 far = centre;
      far[axis] = face + side * 5.0;
      EXPECT_FALSE(m.Inside(far));
      const uint32_t s = m.Insert(proto_at(in), 0);
      EXPECT_NE(s, kNone);
      EXPECT_EQ(m.Insert(proto_at(out), 0), kNone);
      EXPECT_EQ(m.Insert(proto_at(far), 0), kNone);
    }
  EXPECT_FALSE(m.Inside(Vec3(std::nan(""), 0.4, 0.6)));
  EXPECT_FALSE(m.Inside(Vec3(1e300, 0.4, 0.6)));
  EXPECT_EQ(m.Size(), 6u);
  EXPECT_TRUE(m.CheckInvariants());
  // a query far outside the cube finds nothing and reads no memory out of bounds
  for (const Vec3& q : {Vec3(50, 0.4, 0.6), Vec3(-50, -50, -50), Vec3(1e9, 1e9, -1e9)}) {
    const SearchResult r = m.Search(q, Vec3::UnitX(), Bounds::kPredict, 0);
    EXPECT_FALSE(r.Found());
    EXPECT_EQ(r.slot, m.BruteForce(q, Vec3::UnitX(), Bounds::kPredict).slot);
  }
}

// the memory seen from outside, to check it against
struct ModelEntry {
  Vec3 p;  // as stored (single precision)
  uint32_t blends;
  uint64_t deletion;
};

class HeapModel {
 public:
  explicit HeapModel(const LearnerParams& p) : params_(p), m_(p) {}
  PrototypeMemory& Memory() { return m_; }
  const std::map<uint32_t, ModelEntry>& Entries() const { return model_; }

  // the next to go: the smallest deletion index, ties to the lower slot
  uint32_t ExpectedTop() const {
    uint32_t best = kNone;
    for (const auto& [slot, e] : model_)
      if (best == kNone || std::tie(e.deletion, slot) < std::tie(model_.at(best).deletion, best))
        best = slot;
    return best;
  }
  void Insert(const Prototype& P, uint64_t deletion) {
    const bool full = model_.size() >= static_cast<size_t>(params_.max_prototypes);
    const uint32_t victim = full ? ExpectedTop() : kNone;
    const uint64_t deletions = m_.Deletions();
    const uint32_t slot = m_.Insert(P, deletion);
    ASSERT_NE(slot, kNone);
    if (full) {
      model_.erase(victim);
      EXPECT_EQ(m_.Deletions(), deletions + 1);
    } else {
      EXPECT_EQ(m_.Deletions(), deletions);
    }
    ASSERT_EQ(model_.count(slot), 0u) << "a live slot was handed out again";
    model_[slot] = {P.p.cast<float>().cast<double>(), 0, deletion};
  }
  void Update(uint32_t slot, const Prototype& P, uint32_t blends, uint64_t deletion) {
    m_.Update(slot, P, blends, deletion);
    model_[slot] = {P.p.cast<float>().cast<double>(), blends, deletion};
  }
  // everything the memory says agrees with the model
  void Check(bool full) {
    ASSERT_EQ(m_.Size(), model_.size());
    ASSERT_LE(m_.Size(), static_cast<size_t>(params_.max_prototypes));
    ASSERT_EQ(m_.HeapTop(), ExpectedTop());
    if (!full) return;
    ASSERT_TRUE(m_.CheckInvariants());
    size_t alive = 0;
    for (uint32_t s = 0; s < m_.SlotCount(); ++s) {
      const auto it = model_.find(s);
      ASSERT_EQ(m_.Alive(s), it != model_.end()) << s;
      if (it == model_.end()) continue;
      ++alive;
      const StoredPrototype sp = m_.Get(s);
      ASSERT_EQ(sp.proto.p, it->second.p) << s;
      ASSERT_EQ(sp.deletion, it->second.deletion) << s;
      ASSERT_EQ(sp.blends, it->second.blends) << s;
    }
    ASSERT_EQ(alive, model_.size());
  }

 private:
  LearnerParams params_;
  PrototypeMemory m_;
  std::map<uint32_t, ModelEntry> model_;
};

Prototype RandomInside(std::mt19937_64& rng, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Vec3 p;
  for (int k = 0; k < 3; ++k) p[k] = lo[k] + (hi[k] - lo[k]) * u01(rng);
  return *FromVelocities(p, 0.01 * RandomUnit(rng), 0.012 * RandomUnit(rng));
}

void RunHeapOps(const LearnerParams& params, int ops, int check_every, uint32_t seed) {
  HeapModel model(params);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double half = 0.5 * params.grid * params.voxel;
  const Vec3 c(params.center_x, params.center_y, params.center_z);
  const Vec3 lo = c - Vec3::Constant(half), hi = c + Vec3::Constant(half * 0.999999);
  std::uniform_int_distribution<uint64_t> del(0, 400);  // few values: many ties
  size_t updates = 0, moved = 0, deletions_seen = 0;
  for (int i = 0; i < ops; ++i) {
    const double op = u01(rng);
    if (op < 0.5 || model.Entries().empty()) {
      model.Insert(RandomInside(rng, lo, hi), del(rng));
    } else {
      // any live slot: a small move (a blend) or a jump across the cube
      auto it = model.Entries().begin();
      std::advance(it, static_cast<long>(u01(rng) * model.Entries().size()));
      const uint32_t slot = it->first;
      Prototype P = model.Memory().Get(slot).proto;
      if (u01(rng) < 0.5) {
        P.p += 0.03 * RandomUnit(rng);
        P.p = P.p.cwiseMax(lo).cwiseMin(hi);
      } else {
        P = RandomInside(rng, lo, hi);
      }
      const Vec3 before = model.Memory().Get(slot).proto.p;
      model.Update(slot, P, it->second.blends + 1, del(rng) + static_cast<uint64_t>(i));
      ++updates;
      const double v = params.voxel;
      if ((before / v).array().floor().matrix() != (P.p / v).array().floor().matrix()) ++moved;
    }
    if (::testing::Test::HasFatalFailure()) return;
    model.Check(i % check_every == 0);
    if (::testing::Test::HasFatalFailure()) return;
    deletions_seen = model.Memory().Deletions();
  }
  model.Check(true);
  EXPECT_GT(updates, static_cast<size_t>(ops / 4));
  EXPECT_GT(moved, updates / 4);
  EXPECT_GT(deletions_seen, static_cast<size_t>(ops / 10));  // inserts went beyond the bound
  EXPECT_EQ(model.Memory().Size(), static_cast<size_t>(params.max_prototypes));
}

TEST(Memory, HeapInvariantsUnderRandomOperationsSmallGrid) {
  LearnerParams params;
  params.grid = 8;
  params.voxel = 0.04;
  params.max_prototypes = 300;
  RunHeapOps(params, 20000, 7, 71);
}

TEST(Memory, HeapInvariantsUnderRandomOperationsDefaultGrid) {
  LearnerParams params;
  params.max_prototypes = 1000;
  RunHeapOps(params, 6000, 500, 72);
}

TEST(Memory, FullMemoryDeletesSmallestDeletionIndex) {
  LearnerParams params;
  params.max_prototypes = 10;
  PrototypeMemory m(params);
  std::mt19937_64 rng(81);
  const uint64_t deletion[10] = {50, 20, 70, 10, 90, 30, 80, 40, 60, 100};
  std::vector<Prototype> protos;
  std::vector<uint32_t> slots;
  for (int k = 0; k < 10; ++k) {
    protos.push_back(RandomInside(rng, Vec3(-0.5, 0.0, 0.2), Vec3(0.5, 0.8, 1.0)));
    slots.push_back(m.Insert(protos.back(), deletion[k]));
  }
  ASSERT_EQ(m.Size(), 10u);
  EXPECT_EQ(m.Deletions(), 0u);
  // which prototypes are stored: by their deletion index
  auto stored = [&] {
    std::vector<uint64_t> d;
    for (uint32_t s = 0; s < m.SlotCount(); ++s)
      if (m.Alive(s)) d.push_back(m.Get(s).deletion);
    std::sort(d.begin(), d.end());
    return d;
  };
  // each insert into the full memory removes the smallest index: 10, then 20, then 30 ...
  std::vector<uint64_t> expect(deletion, deletion + 10);
  std::sort(expect.begin(), expect.end());
  for (int k = 0; k < 4; ++k) {
    const Prototype P = RandomInside(rng, Vec3(-0.5, 0.0, 0.2), Vec3(0.5, 0.8, 1.0));
    const uint64_t d = 200 + static_cast<uint64_t>(k);
    EXPECT_NE(m.Insert(P, d), kNone);
    expect.erase(expect.begin());
    expect.push_back(d);
    EXPECT_EQ(stored(), expect) << k;
    EXPECT_EQ(m.Size(), 10u);
    EXPECT_EQ(m.Deletions(), static_cast<uint64_t>(k + 1));
    EXPECT_TRUE(m.CheckInvariants());
  }
  // the deleted ones are gone from the search too: the prototype with index 10 was slot 3
  const Prototype& gone = protos[3];
  const SearchResult r = m.BruteForce(gone.p, gone.VIn().normalized(), Bounds::kMerge);
  EXPECT_TRUE(!r.Found() || m.Get(r.slot).deletion >= 200);
  // a new prototype (deletion index = clock, R(0) = 0) is the first to go after a blend
  // has pushed the others' indices up: reinforce 60, then insert two at a low clock
  uint32_t s60 = kNone;
  for (uint32_t s = 0; s < m.SlotCount(); ++s)
    if (m.Alive(s) && m.Get(s).deletion == 60) s60 = s;
  ASSERT_NE(s60, kNone);
  m.Update(s60, m.Get(s60).proto, 1, 5000);
  const Prototype fresh = RandomInside(rng, Vec3(-0.5, 0.0, 0.2), Vec3(0.5, 0.8, 1.0));
  const uint32_t fs = m.Insert(fresh, 1);  // removes 50, the smallest now
  EXPECT_EQ(m.HeapTop(), fs);
  m.Insert(fresh, 2);  // removes the fresh one
  EXPECT_FALSE(m.Alive(fs) && m.Get(fs).deletion == 1);
  EXPECT_TRUE(m.Alive(s60));
  EXPECT_EQ(m.Get(s60).deletion, 5000u);
  EXPECT_TRUE(m.CheckInvariants());
}

TEST(Memory, UpdateMovesAPrototypeBetweenVoxels) {
  const LearnerParams params;
  PrototypeMemory m(params);
  const Prototype a =
      *MakePrototype(Vec3(0.1, 0.3, 0.5), Vec3(0.11, 0.3, 0.5), Vec3(0.12, 0.3, 0.5));
  const uint32_t s = m.Insert(a, 0);
  Prototype b = a;
  b.p = Vec3(-0.4, 0.9, 1.1);  // far away
  m.Update(s, b, 3, 700);
  EXPECT_TRUE(m.CheckInvariants());
  const Vec3 u = a.VIn().normalized();
  EXPECT_FALSE(m.Search(a.p, u, Bounds::kPredict, 0).Found());
  const SearchResult r = m.Search(b.p, u, Bounds::kPredict, 0);
  ASSERT_TRUE(r.Found());
  EXPECT_EQ(r.slot, s);
  EXPECT_EQ(m.Get(s).blends, 3u);
  EXPECT_EQ(m.Get(s).deletion, 700u);
  EXPECT_EQ(m.Size(), 1u);
}

// Many prototypes in few voxels (chains of several chunks, heads growing and shrinking
// through half and whole chunks, entries moving between voxels), duplicates (ties on d): the
// layout stays consistent after every operation, the search returns what brute force returns,
// and a saved and loaded copy equals the original.
TEST(Memory, DenseVoxelsUnderRandomOperations) {
  LearnerParams params;
  params.max_prototypes = 160;
  PrototypeMemory m(params);
  std::mt19937_64 rng(91);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // a 4 cm voxel corner of the default grid, and a 12 cm and a 4 cm region from it
  const Vec3 corner(0.0, 0.4, 0.6);
  auto random_in = [&](double side) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = corner[k] - 0.5 * side + side * u01(rng);
    return *FromVelocities(p, 0.01 * RandomUnit(rng), 0.012 * RandomUnit(rng));
  };
  std::vector<uint32_t> live;
  size_t full = 0, queries = 0;  // operations on a full memory, queries compared
  for (int i = 0; i < 12000; ++i) {
    const double op = u01(rng);
    if (op < 0.45 || live.empty()) {
      Prototype P = random_in(u01(rng) < 0.5 ? 0.04 : 0.12);
      if (!live.empty() && u01(rng) < 0.2)
        P = m.Get(live[static_cast<size_t>(u01(rng) * live.size())]).proto;
      ASSERT_NE(m.Insert(P, static_cast<uint64_t>(u01(rng) * 50)), kNone);
    } else {
      const uint32_t slot = live[static_cast<size_t>(u01(rng) * live.size())];
      Prototype P = m.Get(slot).proto;
      if (op < 0.75) {
        P.p += 0.01 * RandomUnit(rng);  // a blend: often the same voxel, sometimes the next
      } else {
        P = random_in(0.12);
      }
      m.Update(slot, P, m.Get(slot).blends + 1, static_cast<uint64_t>(i));
    }
    ASSERT_TRUE(m.CheckInvariants()) << "operation " << i;
    live.clear();
    for (uint32_t s = 0; s < m.SlotCount(); ++s)
      if (m.Alive(s)) live.push_back(s);
    if (i % 40 == 0) {
      for (int q = 0; q < 10; ++q) {
        const Prototype P = m.Get(live[static_cast<size_t>(u01(rng) * live.size())]).proto;
        const Vec3 p = q % 2 ? P.p : random_in(0.16).p;
        const Vec3 u = q % 3 ? Vec3(P.VIn().normalized()) : RandomUnit(rng);
        for (const Bounds b : {Bounds::kPredict, Bounds::kMerge}) {
          const SearchResult fast = m.Search(p, u, b, 0), brute = m.BruteForce(p, u, b);
          ASSERT_EQ(fast.slot, brute.slot) << "operation " << i;
          ASSERT_EQ(fast.d, brute.d) << "operation " << i;
          ASSERT_EQ(brute.compared, static_cast<int>(m.Size()));
          ++queries;
        }
      }
    }
    if (i % 1000 == 999) {
      PrototypeMemory copy(params);
      std::string why;
      ASSERT_TRUE(copy.Import(m.ExportSlots(), m.HeapArray(), m.FreeSlots(), m.Deletions(), &why))
          << why;
      EXPECT_TRUE(copy == m);
      EXPECT_TRUE(copy.CheckInvariants());
    }
    full += m.Size() == 160u;
  }
  EXPECT_EQ(m.Size(), 160u);
  EXPECT_GT(m.Deletions(), 1000u);
  EXPECT_GT(queries, 5000u);
  EXPECT_GT(full, 10000u);
}

}  // namespace
}  // namespace sticky::learning
