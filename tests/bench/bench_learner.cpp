// Cost per sample of the learner: Observe(sample) + PredictNext() on a memory held at its bound
// of N = 1k, 5k, 20k prototypes (each insert then deletes one), for both variants; and the bytes
// a stored prototype costs. See RESULTS.md.
//
// One benchmark iteration is a block of kBlock consecutive samples of the session's
// continuation, timed sample by sample (steady_clock); the reported Time is per block, i.e. in
// ms per 1000 samples = us per sample. The counters hold the per-sample distribution.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <time.h>

#include <Eigen/Core>

#include "sticky/learning/evaluate.h"
#include "sticky/learning/learner.h"
#include "sticky/learning/memory.h"
#include "sticky/learning/params.h"
#include "sticky/learning/prototype.h"

#include "bench_common.h"

namespace {

using sticky::learning::Learner;
using sticky::learning::LearnerParams;
using sticky::learning::Prediction;
using sticky::learning::PrototypeMemory;
using sticky::learning::Quantile;
using sticky::learning::Variant;
using Clock = std::chrono::steady_clock;

constexpr size_t kSessionSamples = 200000;  // 5.6 hours at 10 Hz; filling 20k takes 33k-52k
constexpr uint32_t kSeed = 7;
constexpr int kBlock = 1000;  // samples per benchmark iteration
constexpr int kBlocks = 40;   // iterations: 40,000 timed samples per configuration

// spread 1: a compact workspace (about 65 x 55 x 40 cm), 2: twice the drift (bench_common.cpp)
const std::vector<Eigen::Vector3d>& Session(int spread) {
  static const auto s1 = sticky::bench::DriftingSession(kSessionSamples, kSeed, 1.0);
  static const auto s2 = sticky::bench::DriftingSession(kSessionSamples, kSeed, 2.0);
  return spread == 2 ? s2 : s1;
}

struct Filled {
  Learner learner;
  size_t next = 0;  // first sample of the continuation
};

// A learner with max_prototypes = n fed the session until its memory is full (cached).
const Filled* GetFilled(int n, Variant v, int spread) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<Filled>> cache;
  auto& slot = cache[{n, static_cast<int>(v), spread}];
  if (!slot) {
    LearnerParams p;
    p.ApplyVariant(v);
    p.max_prototypes = n;
    auto f = std::make_unique<Filled>(Filled{Learner(p), 0});
    if (!sticky::bench::FillTo(f->learner, Session(spread), static_cast<size_t>(n), &f->next))
      return nullptr;
    std::fprintf(stderr, "[fill] %s, spread %d, max %d: full after %zu samples (%.0f min): %s\n",
                 v == Variant::kPaper ? "paper" : "improved", spread, n, f->next, f->next / 600.0,
                 sticky::bench::Describe(f->learner.Memory(), p).c_str());
    slot = std::move(f);
  }
  return slot.get();
}

double ThreadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * double(ts.tv_sec) + 1e-3 * double(ts.tv_nsec);
}

// cost of one steady_clock::now(), the smallest of 20 batches (other processes only add)
double ClockOverheadNs() {
  constexpr int n = 10000;
  double best = 1e30;
  for (int batch = 0; batch < 20; ++batch) {
    const auto t0 = Clock::now();
    Clock::time_point t{};
    for (int i = 0; i < n; ++i) {
      t = Clock::now();
      benchmark::DoNotOptimize(t);
    }
    best = std::min(best, std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / n);
  }
  return best;
}

// kBlock samples of Observe + PredictNext, each timed; returns the block's summed us. Not
// inlined, so that a profiler can collect exactly this (valgrind --toggle-collect=*TimedBlock*).
[[gnu::noinline]] double TimedBlock(Learner& learner, const std::vector<Eigen::Vector3d>& session,
                                    size_t* next, std::vector<double>* total,
                                    std::vector<double>* observe, std::vector<double>* predict,
                                    size_t* matched) {
  double block = 0.0;
  for (int i = 0; i < kBlock; ++i) {
    const Eigen::Vector3d& z = session[(*next)++];
    const auto t0 = Clock::now();
    learner.Observe(z);
    const auto t1 = Clock::now();
    const Prediction pr = learner.PredictNext();
    const auto t2 = Clock::now();
    benchmark::DoNotOptimize(pr);
    const double us = std::chrono::duration<double, std::micro>(t2 - t0).count();
    total->push_back(us);
    observe->push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    predict->push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
    if (pr.matched) ++*matched;
    block += us;
  }
  return block;
}

// Args: N, variant (0 paper, 1 improved), spread (1 compact workspace, 2 twice the drift)
void BM_Sample(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Variant v = state.range(1) == 0 ? Variant::kPaper : Variant::kImproved;
  const int spread = static_cast<int>(state.range(2));
  const Filled* f = GetFilled(n, v, spread);
  if (!f) {
    state.SkipWithError("the session ended before the memory was full");
    return;
  }
  Learner learner = f->learner;  // every run continues from the same full memory
  const auto& session = Session(spread);
  size_t next = f->next;
  const auto stats0 = learner.Stats();
  const uint64_t deletions0 = learner.Memory().Deletions();
  std::vector<double> total, observe, predict;
  total.reserve(kBlock * kBlocks);
  observe.reserve(kBlock * kBlocks);
  predict.reserve(kBlock * kBlocks);
  size_t matched = 0;
  double cpu_us = 0.0;
  for (auto _ : state) {
    if (next + kBlock > session.size()) {
      state.SkipWithError("session too short for the continuation");
      break;
    }
    const double c0 = ThreadCpuUs();
    const double block = TimedBlock(learner, session, &next, &total, &observe, &predict, &matched);
    cpu_us += ThreadCpuUs() - c0;
    state.SetIterationTime(block * 1e-6);
  }
  if (total.empty()) return;
  const double samples = static_cast<double>(total.size());
  const auto& st = learner.Stats();
  double mean = 0.0;
  for (double t : total) mean += t;
  mean /= samples;
  state.counters["us_med"] = Quantile(total, 0.5);
  state.counters["us_p90"] = Quantile(total, 0.9);
  state.counters["us_p99"] = Quantile(total, 0.99);
  state.counters["us_mean"] = mean;
  // this thread's CPU time per sample (blocks include the clock reads): unlike the wall-clock
  // mean it leaves out the time other processes held the core
  state.counters["cpu_us_mean"] = cpu_us / samples;
  state.counters["obs_med"] = Quantile(observe, 0.5);
  state.counters["pred_med"] = Quantile(predict, 0.5);
  state.counters["matched"] = static_cast<double>(matched) / samples;
  state.counters["search/s"] = static_cast<double>(st.searches - stats0.searches) / samples;
  state.counters["ins/s"] = static_cast<double>(st.inserted - stats0.inserted) / samples;
  state.counters["blend/s"] = static_cast<double>(st.blended - stats0.blended) / samples;
  state.counters["del/s"] =
      static_cast<double>(learner.Memory().Deletions() - deletions0) / samples;
  state.counters["size"] = static_cast<double>(learner.Memory().Size());
  state.counters["mem_kB"] = static_cast<double>(learner.Memory().MemoryBytes()) / 1024.0;
  state.counters["fill"] = static_cast<double>(f->next);
  state.SetLabel(std::string(v == Variant::kPaper ? "paper" : "improved") +
                 (spread == 2 ? ", wide" : ", compact"));
}

// Bytes per stored prototype: the static per-prototype figure, and the real one of a full memory
// (everything MemoryBytes() counts beyond the grid heads and the occupancy bitmap, per live
// prototype; the vectors' spare capacity included), as grown by the learner and as copied.
void CountBytes(benchmark::State& state, const PrototypeMemory& m, const LearnerParams& params) {
  for (auto _ : state) benchmark::DoNotOptimize(m.MemoryBytes());
  const double heads = static_cast<double>(m.GridHeads() * sizeof(uint32_t));
  const double bitmap = static_cast<double>((m.GridHeads() + 63) / 64 * sizeof(uint64_t));
  // an empty memory holds only heads, bitmap and the two offset lists
  const PrototypeMemory empty(params);
  const double size = static_cast<double>(m.Size());
  state.counters["static_B"] = static_cast<double>(PrototypeMemory::BytesPerPrototype());
  state.counters["real_B"] = (static_cast<double>(m.MemoryBytes()) - heads - bitmap) / size;
  state.counters["real_B_no_offs"] =
      (static_cast<double>(m.MemoryBytes()) - static_cast<double>(empty.MemoryBytes())) / size;
  // a copy (as after Load, or the learner copied for BM_Sample) allocates exactly what it holds
  const PrototypeMemory copy = m;
  state.counters["real_B_copy"] = (static_cast<double>(copy.MemoryBytes()) - heads - bitmap) / size;
  state.counters["offsets_kB"] =
      (static_cast<double>(empty.MemoryBytes()) - heads - bitmap) / 1024.0;
  state.counters["heads_kB"] = heads / 1024.0;
  state.counters["bitmap_kB"] = bitmap / 1024.0;
  state.counters["slots"] = static_cast<double>(m.SlotCount());
  state.counters["size"] = size;
  state.counters["total_kB"] = static_cast<double>(m.MemoryBytes()) / 1024.0;
  // occupied voxels (the sparser, the more partly filled chunks)
  std::map<int64_t, int> per_voxel;
  const double half = 0.5 * params.grid * params.voxel;
  const double lo[3] = {params.center_x - half, params.center_y - half, params.center_z - half};
  for (const auto& r : m.ExportSlots()) {
    if (!r.alive) continue;
    int64_t key = 0;
    for (int k = 0; k < 3; ++k)
      key = key * params.grid +
            std::clamp<int64_t>(static_cast<int64_t>(std::floor((r.f[k] - lo[k]) / params.voxel)),
                                0, params.grid - 1);
    ++per_voxel[key];
  }
  state.counters["voxels"] = static_cast<double>(per_voxel.size());
}

// Args: N, spread (1 compact, 2 wide, 0 sparse: N prototypes inserted straight into the memory,
// one per voxel, in every sixth voxel of the grid)
void BM_Bytes(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int spread = static_cast<int>(state.range(1));
  if (spread == 0) {
    LearnerParams p;
    p.max_prototypes = n;
    PrototypeMemory m(p);
    const double half = 0.5 * p.grid * p.voxel;
    for (int k = 0; k < n; ++k) {
      const int v = 6 * k, x = v % p.grid, y = v / p.grid % p.grid, z = v / (p.grid * p.grid);
      const Eigen::Vector3d c(p.center_x - half + (x + 0.5) * p.voxel,
                              p.center_y - half + (y + 0.5) * p.voxel,
                              p.center_z - half + (z + 0.5) * p.voxel);
      const auto proto = sticky::learning::FromVelocities(c, Eigen::Vector3d(0.01, 0.0, 0.0),
                                                          Eigen::Vector3d(0.01, 0.001, 0.0));
      if (!proto || m.Insert(*proto, static_cast<uint64_t>(k)) == sticky::learning::kNone) {
        state.SkipWithError("could not fill the sparse memory");
        return;
      }
    }
    CountBytes(state, m, p);
    state.SetLabel("sparse, one prototype per voxel");
    return;
  }
  const Filled* f = GetFilled(n, Variant::kImproved, spread);
  if (!f) {
    state.SkipWithError("the session ended before the memory was full");
    return;
  }
  CountBytes(state, f->learner.Memory(), f->learner.Params());
  state.counters["learner_kB"] = static_cast<double>(f->learner.MemoryBytes()) / 1024.0;
  state.SetLabel(spread == 2 ? "improved, wide" : "improved, compact");
}

void BM_ClockOverhead(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(Clock::now());
  state.counters["ns_per_now"] = ClockOverheadNs();
}

BENCHMARK(BM_ClockOverhead)->Iterations(1);
BENCHMARK(BM_Sample)
    ->ArgNames({"N", "improved", "spread"})
    ->ArgsProduct({{1000, 5000, 20000}, {0, 1}, {1}})
    ->Args({20000, 0, 2})
    ->Args({20000, 1, 2})
    ->UseManualTime()
    ->Iterations(kBlocks)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bytes)
    ->ArgNames({"N", "spread"})
    ->Args({1000, 1})
    ->Args({5000, 1})
    ->Args({20000, 1})
    ->Args({20000, 2})
    ->Args({20000, 0})
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
