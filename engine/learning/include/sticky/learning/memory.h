// Prototype memory: the voxel array with nearest-first search (sec 2.2) and the
// reinforcement-ordered deletion heap (sec 2.3, eq 14).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include <vector>

#include "sticky/learning/params.h"
#include "sticky/learning/prototype.h"

namespace sticky::learning {

inline constexpr uint32_t kNone = 0xFFFFFFFFu;

/// One entry of the pre-sorted voxel offset list: (dx, dy, dz) and the minimum distance
/// d_k (m) between any point of a voxel and any point of the voxel so offset.
struct VoxelOffset {
  int dx, dy, dz;
  double dk;
};

/// All offsets with d_k <= bound, sorted by d_k (ties in a fixed order); first (0,0,0,0).
std::vector<VoxelOffset> MakeOffsetList(double voxel, double bound);

/// The metric of eqs 8-11 with bounds (M_p, M_a), evaluated without acos/cos where M_a is
/// pi / 2^(k+1) (double-angle identities), exactly as the voxel search and brute force do.
class Metric {
 public:
  Metric(double mp, double ma);
  /// d for a position difference squared and the cosine of the angle between unit directions.
  float operator()(float dist_sq, float cos_theta) const;
  /// The same for a fixed number of doublings K (K = Doublings()), for the search's inner
  /// loops (defined in metric_kernels.h, instantiated in metric.cpp for K = 0 to 3).
  template <int K>
  float Eval(float dist_sq, float cos_theta) const;
  float General(float dist_sq, float cos_theta) const;
  /// k with M_a = pi / 2^(k+1) for k = 0..3, else -1 (the acos/cos path).
  int Doublings() const { return doublings_; }
  double MatchBound() const { return mp_; }

 private:
  double mp_, ma_;
  float inv_mp_;
  int doublings_;
  float factor_;  ///< pi / (2 M_a)
};

/// What a search found, and what it cost.
struct SearchResult {
  uint32_t slot = kNone;  ///< best prototype with d <= 1, or kNone
  float d = 0.0f;
  int voxels = 0;    ///< offset-list entries visited
  int compared = 0;  ///< prototypes whose distance was computed
  bool cut = false;  ///< the budget ended the search before it terminated by itself
  bool Found() const { return slot != kNone; }
};

/// A stored prototype, widened to double (the memory keeps it in single precision).
struct StoredPrototype {
  Prototype proto;
  uint32_t blends = 0;    ///< blend count n (a fresh prototype: 0)
  uint64_t deletion = 0;  ///< deletion index (clock units)
};

/// Which search: the prediction bounds (M_p, M_a) or the merge bounds (M*_p, M*_a).
enum class Bounds { kPredict, kMerge };

class PrototypeMemory {
 public:
  explicit PrototypeMemory(const LearnerParams& params);

  /// Nearest prototype under the metric for the query (position p, unit direction u),
  /// visiting voxels nearest-first and stopping early; budget 0 = unlimited voxels.
  SearchResult Search(const Vec3& p, const Vec3& u, Bounds bounds, int budget) const;
  /// The same answer by comparing every stored prototype (for tests and benchmarks).
  SearchResult BruteForce(const Vec3& p, const Vec3& u, Bounds bounds) const;

  /// True if p lies inside the cube (only such prototypes are stored).
  bool Inside(const Vec3& p) const;
  /// Stores a new prototype with the given deletion index; when the memory is full the
  /// prototype with the smallest deletion index is deleted first. Returns the slot, or kNone
  /// if p lies outside the cube.
  uint32_t Insert(const Prototype& proto, uint64_t deletion);
  /// Replaces a stored prototype's values (after a blend), moving it to its new voxel and
  /// repositioning it in the heap.
  void Update(uint32_t slot, const Prototype& proto, uint32_t blends, uint64_t deletion);

  /// The prototype in slot, widened to double (as used by prediction and blending).
  StoredPrototype Get(uint32_t slot) const;
  bool Alive(uint32_t slot) const { return slot < cold_.size() && cold_[slot].heap_pos != kNone; }
  size_t Size() const { return heap_.size(); }
  size_t SlotCount() const { return cold_.size(); }
  uint64_t Deletions() const { return deletions_; }
  /// The slot at the top of the deletion heap (next to go), or kNone.
  uint32_t HeapTop() const { return heap_.empty() ? kNone : heap_[0]; }
  const std::vector<uint32_t>& HeapArray() const { return heap_; }
  const std::vector<uint32_t>& FreeSlots() const { return free_; }
  /// Checks the heap order, the heap positions and the voxel lists; false if anything is off.
  bool CheckInvariants() const;

  size_t GridHeads() const { return heads_.size(); }
  const std::vector<VoxelOffset>& PredictOffsets() const { return predict_offsets_; }
  const std::vector<VoxelOffset>& MergeOffsets() const { return merge_offsets_; }
  /// Bytes allocated by the memory (grid heads, bitmap, prototypes, heap, offset lists).
  size_t MemoryBytes() const;
  /// Bytes per stored prototype beyond the grid heads and offset lists, by layout: its cold
  /// record, its heap entry and a quarter of a full chunk (with its links). An empty lane in
  /// some voxels' heads (at most one per occupied voxel) and spare capacity come on top
  /// (MemoryBytes counts them).
  static constexpr size_t BytesPerPrototype() {
    return sizeof(Cold) + sizeof(uint32_t) + (sizeof(Chunk) + 2 * sizeof(uint32_t)) / kLanes;
  }

  /// A slot exactly as stored (single precision), for saving and loading.
  struct RawSlot {
    bool alive = false;
    float f[14] = {};  ///< p, matched direction u, v, a, T (w, x, y, z)
    uint32_t blends = 0;
    uint64_t deletion = 0;
  };
  std::vector<RawSlot> ExportSlots() const;
  /// Replaces the whole contents with saved slots, heap order and free list, after checking
  /// them (finite, inside the cube, a valid heap of exactly the live slots). On failure
  /// returns false with the reason and leaves the memory unchanged.
  bool Import(const std::vector<RawSlot>& slots, const std::vector<uint32_t>& heap,
              const std::vector<uint32_t>& free_slots, uint64_t deletions, std::string* why);

  bool operator==(const PrototypeMemory& o) const;

 private:
  // Each voxel's prototypes lie in a short chain of chunks, structure of arrays, so that the
  // search compares four at a time: the position p and the direction u the metric compares,
  // and the slot of each lane. The chain's first element, the voxel's head, holds n mod 4 of
  // the voxel's n prototypes (4 if that is 0): 3 or 4 in a whole chunk, 1 or 2 in half a chunk
  // (lanes 0-1 or 2-3; the other half belongs to another voxel or is free). Every further
  // element is a full chunk. So at most one lane per voxel is empty, and the search treats a
  // head, half or whole, as a chunk and a mask of its lanes. Empty lanes hold zeros and slot
  // kNone (but a free half keeps its backward link in the slot of its second lane).
  static constexpr uint32_t kLanes = 4;
  struct alignas(16) Chunk {
    float x[4], y[4], z[4];
    float ux[4], uy[4], uz[4];
    uint32_t slot[4];
  };
  // A voxel's head in heads_: chunk << 4 | half << 3 | high << 2 | (count - 1), where half says
  // that the head is half a chunk and high which half; kNone for an empty voxel. (Chunks number
  // fewer than the prototypes, and max_prototypes <= 10^7 < 2^28.)
  static constexpr uint32_t kHalfBit = 8;
  // the rest of a prototype, per slot; the deletion index in two halves keeps the record at
  // 4-byte alignment (52 B)
  struct Cold {
    float v[3];
    float a;
    float q[4];  // w, x, y, z
    uint32_t blends;
    uint32_t heap_pos;  // kNone for a free slot
    uint32_t loc;       // chunk << 2 | lane; kNone for a free slot
    uint32_t deletion_lo, deletion_hi;
    uint64_t Deletion() const { return uint64_t{deletion_hi} << 32 | deletion_lo; }
    void SetDeletion(uint64_t d) {
      deletion_lo = static_cast<uint32_t>(d);
      deletion_hi = static_cast<uint32_t>(d >> 32);
    }
  };

  template <int K>
  SearchResult SearchImpl(const Vec3& p, const Vec3& u, Bounds bounds, int budget) const;
  uint32_t VoxelOf(const float p[3]) const;
  void VoxelCoords(const Vec3& p, int c[3]) const;
  // stores (p, u) of slot in the head of p's voxel, recording where in cold_[slot].loc
  void Place(uint32_t slot, const float pu[6]);
  // takes slot out of its voxel's chain: the head's last entry moves into its lane
  void Unplace(uint32_t slot);
  // chunks whole (c) and halves (e = c << 1 | high) from the pool
  uint32_t NewChunk();
  void FreeChunk(uint32_t c);
  uint32_t NewHalf();
  void FreeHalf(uint32_t e);
  bool HalfIsFree(uint32_t e) const;
  uint32_t& HalfPrev(uint32_t e);
  void PushFreeHalf(uint32_t e);
  void UnlinkFreeHalf(uint32_t e);
  // the lane at loc (chunk << 2 | lane): read (p, u, slot), write (and point the slot's loc
  // at it), clear
  uint32_t ReadLane(uint32_t loc, float pu[6]) const;
  void WriteLane(uint32_t loc, const float pu[6], uint32_t slot);
  void ClearLane(uint32_t loc);
  void MoveLane(uint32_t from, uint32_t to);
  void EncodeCold(uint32_t slot, const Prototype& proto);
  void EncodeHot(const Prototype& proto, float pu[6]) const;
  Vec3 MatchDirection(const Prototype& proto) const;
  void Remove(uint32_t slot);
  // heap on (deletion, slot)
  bool Less(uint32_t a, uint32_t b) const;
  void SiftUp(size_t i);
  void SiftDown(size_t i);
  void HeapFix(size_t i);
  void HeapSet(size_t i, uint32_t slot);

  int grid_;
  double voxel_, inv_voxel_;
  Vec3 min_corner_;
  size_t max_;
  bool literal_match_;
  Metric predict_metric_, merge_metric_;
  std::vector<VoxelOffset> predict_offsets_, merge_offsets_;
  // the offset lists as the search walks them: linear index step and d_k / M_p
  struct Step {
    int32_t delta;  // |delta| < grid^3 <= 2^24
    float dk_scaled;
    int8_t dx, dy, dz;  // |d| <= kMaxReach
  };
  std::vector<Step> predict_steps_, merge_steps_;
  static constexpr int kMaxReach = 40;  // LearnerParams::Validate keeps mp / voxel below this
  int predict_reach_ = 0, merge_reach_ = 0;
  std::vector<uint32_t> heads_;     // per voxel (see kHalfBit)
  std::vector<uint64_t> occupied_;  // one bit per voxel
  std::vector<Chunk> chunks_;
  // two per chunk, one per half e: the next (full) chunk of the chain after half e, or after
  // the whole chunk c at 2c (2c + 1 then unused); in the free lists, the next free one
  std::vector<uint32_t> next_;
  // free whole chunks (through next_[2c]); free halves, doubly linked (through next_[e] and
  // HalfPrev), each the half of a chunk whose other half is in use
  uint32_t free_chunks_ = kNone, free_halves_ = kNone;
  std::vector<Cold> cold_;
  std::vector<uint32_t> heap_;
  std::vector<uint32_t> free_;
  uint64_t deletions_ = 0;
};

}  // namespace sticky::learning
