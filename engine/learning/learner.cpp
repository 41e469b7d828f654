#include "sticky/learning/learner.h"

#include <algorithm>
#include <cmath>

namespace sticky::learning {

Learner::Learner(const LearnerParams& params)
    : params_((params.Validate(), params)),
      memory_(params_),
      smoothing_weights_(SmoothingWeights(params_.smoothing, params_.sg_smoothing)) {
  smoothing_.reserve(static_cast<size_t>(params_.smoothing));
}

void Learner::SetParams(const LearnerParams& p) {
  p.Validate();
  for (const char* name :
       {"voxel", "grid", "center_x", "center_y", "center_z", "mp", "ma", "mp_merge", "ma_merge",
        "smoothing", "delay", "max_prototypes", "literal_match"})
    if (p.Get(name) != params_.Get(name))
      throw ParamError("parameter " + std::string(name) + " cannot change on a learner that " +
                       "holds memory (it is " + params_.Get(name) + ")");
  params_ = p;
  smoothing_weights_ = SmoothingWeights(params_.smoothing, params_.sg_smoothing);
  next_.reset();
}

TrajectoryState Learner::Start() const {
  if (!params_.tracker || tracked_ == 0) return raw_;
  TrajectoryState s;
  s.p0 = x_;
  s.p1 = x_ - v_;
  s.p2 = s.p1 - v_prev_;
  s.points = std::min(tracked_, 3);
  return s;
}

Vec3 Learner::Capped(const Vec3& step) const {
  // a guard, not a fix: the paper's speed ratio can grow a step geometrically (section 9.1-9.2);
  // no step may exceed the cube's side, so values stay finite however long a rollout runs
  const double limit = params_.grid * params_.voxel;
  const double n = step.norm();
  return n > limit ? Vec3(step * (limit / n)) : step;
}

Prediction Learner::Extrapolate(const TrajectoryState& s) const {
  Prediction out;
  out.p = s.p0;
  if (s.points < 2) return out;
  const Vec3 step = s.p0 - s.p1;
  const double len = step.norm();
  if (!(len >= kMinStep)) return out;
  // the trajectory's own latest prototype, g_p = 0; the paper's speed ratio a compounds at
  // every step (9.2), the improved extrapolation keeps the speed and the last bend
  Vec3 nominal = step;
  if (s.points >= 3) {
    if (const auto own = MakePrototype(s.p2, s.p1, s.p0)) {
      const double speed =
          params_.const_extrapolation ? len : ((1.0 - params_.gv) * own->a + params_.gv) * len;
      nominal = speed * (own->T * (step / len));
    }
  }
  out.p = s.p0 + Capped(nominal);
  return out;
}

Learner::Candidates Learner::Propose(const TrajectoryState& s) {
  bool searched = false, cut = false;
  Candidates c = Proposed(s, &searched, &cut);
  if (searched) ++stats_.searches;
  if (cut) ++stats_.cut;
  return c;
}

Learner::Candidates Learner::Proposed(const TrajectoryState& s, bool* searched, bool* cut) const {
  Candidates c;
  c.extrapolated = Extrapolate(s);
  if (s.points < 2) return c;
  const Vec3 step = s.p0 - s.p1;
  const double len = step.norm();
  if (!(len >= kMinStep)) return c;  // at rest: no direction to follow
  const Vec3 u = step / len;

  // the paper searches with P'_{j-1} (position p'_{j-1}); the project with p'_j
  const Vec3& query = params_.literal_match ? s.p1 : s.p0;
  const SearchResult r = memory_.Search(query, u, Bounds::kPredict, params_.search_budget);
  *searched = true;
  *cut = r.cut;
  if (!r.Found()) return c;

  const Prototype P = memory_.Get(r.slot).proto;
  const double vi = P.v.norm();
  // eq 7: the speed, blended toward the stored speed; g_s damps it further (section 9.5)
  double s_j = (1.0 - params_.gv) * P.a * len + params_.gv * vi;
  s_j += params_.gs * (vi - s_j);
  // the bend per sample, scaled to keep the curvature when the speed differs (9.4)
  // (capped: near a stop the stored step is tiny and the ratio meaningless)
  const Quat T = params_.bend_scale && vi >= kMinStep
                     ? ScaleRotation(P.T, std::min(params_.bend_scale_max, s_j / vi))
                     : P.T;
  const Vec3 nominal = s_j * (T * u);
  // eq 6, plus the direction damping of 9.5: toward the stored direction at the current
  // speed, so that a path performed faster or slower keeps its own speed
  const Vec3 toward = vi >= kMinStep ? Vec3(P.v * (s_j / vi)) : nominal;
  c.from_memory = true;
  c.remembered.p =
      s.p0 + Capped(nominal + params_.gp * (P.p - s.p0) + params_.gd * (toward - nominal));
  c.remembered.matched = true;
  c.remembered.slot = r.slot;
  c.remembered.d = r.d;
  return c;
}

Prediction Learner::Choose(const Candidates& c) const {
  return c.from_memory && !veto_ ? c.remembered : c.extrapolated;
}

Prediction Learner::Step(const TrajectoryState& s) {
  return Choose(Propose(s));
}

Prediction Learner::PredictNext() {
  if (!next_) next_ = Propose(Start());
  return Choose(*next_);
}

template <class StepFn>
void Learner::RollForward(int horizon, StepFn step, std::vector<Prediction>* out) const {
  out->clear();
  if (stats_.samples == 0 || horizon <= 0) return;
  out->reserve(static_cast<size_t>(horizon));
  TrajectoryState s = Start();
  for (int h = 1; h <= horizon; ++h) {
    const Prediction p = step(s, h);
    out->push_back(p);
    s.p2 = s.p1;
    s.p1 = s.p0;
    s.p0 = p.p;
    s.points = std::min(s.points + 1, 3);
  }
}

std::vector<Prediction> Learner::Predict(int horizon) {
  std::vector<Prediction> out;
  RollForward(
      horizon, [this](const TrajectoryState& s, int h) { return h == 1 ? PredictNext() : Step(s); },
      &out);
  return out;
}

std::vector<Prediction> Learner::Rollout(int horizon) const {
  std::vector<Prediction> out;
  Rollout(horizon, &out);
  return out;
}

void Learner::Rollout(int horizon, std::vector<Prediction>* out) const {
  // the cached first step, when there is one, is what Propose(Start()) gives: memory and the
  // state have not changed since it was made (Observe, Restart and SetParams drop it)
  RollForward(
      horizon,
      [this](const TrajectoryState& s, int h) {
        if (h == 1 && next_) return Choose(*next_);
        bool searched = false, cut = false;
        return Choose(Proposed(s, &searched, &cut));
      },
      out);
}

void Learner::Restart() {
  raw_ = TrajectoryState{};
  x_ = v_ = v_prev_ = Vec3::Zero();
  tracked_ = 0;
  smoothing_.clear();
  next_.reset();
}

void Learner::Shift(const Vec3& d) {
  if (!d.allFinite()) return;
  raw_.p0 += d;
  raw_.p1 += d;
  raw_.p2 += d;
  x_ += d;
  for (Prototype& p : smoothing_) p.p += d;
  for (Prototype& p : delay_) p.p += d;
  next_.reset();
}

bool Learner::Observe(const Vec3& z) {
  if (!z.allFinite() || z.cwiseAbs().maxCoeff() > kMaxCoordinate) {
    ++stats_.rejected;
    // a lost sample: the tracker coasts on its prediction, learning restarts after the gap
    if (params_.tracker && tracked_ >= 2) {
      const Prediction pred = PredictNext();
      v_prev_ = v_;
      v_ = pred.p - x_;
      x_ = pred.p;
    }
    raw_.points = 0;
    smoothing_.clear();
    next_.reset();
    return false;
  }

  // the one-step prediction made for this sample, scored and used by the tracker
  if (Start().points >= 2) {
    if (!next_) next_ = Propose(Start());
    const Candidates cand = *next_;
    const Prediction chosen = Choose(cand);
    if (params_.arbiter && cand.from_memory) {
      // which predictor has been right lately: memory, or the trajectory's own extrapolation
      const double r = params_.arbiter_rate;
      memory_err_ += r * ((z - cand.remembered.p).squaredNorm() - memory_err_);
      extrap_err_ += r * ((z - cand.extrapolated.p).squaredNorm() - extrap_err_);
    }
    if (params_.tracker && tracked_ >= 2) {
      // the tracker's prediction step is eqs 6-7 themselves, so fed its own prediction it is
      // unchanged; it trusts a prediction from memory more than an extrapolation
      const Vec3 residual = z - chosen.p;
      const double alpha = chosen.matched ? params_.tracker_alpha : params_.extrap_alpha;
      const double beta = chosen.matched ? params_.tracker_beta : params_.extrap_beta;
      v_prev_ = v_;
      v_ = (chosen.p - x_) + beta * residual;
      x_ = chosen.p + alpha * residual;
    }
  }
  veto_ = params_.arbiter && memory_err_ > extrap_err_;
  if (params_.tracker) {
    if (tracked_ == 0) {
      x_ = z;
      v_.setZero();
    } else if (tracked_ == 1) {
      v_ = z - x_;
      x_ = z;
    }
    tracked_ = std::min(tracked_ + 1, 3);
  }

  ++stats_.samples;
  raw_.p2 = raw_.p1;
  raw_.p1 = raw_.p0;
  raw_.p0 = z;
  raw_.points = std::min(raw_.points + 1, 3);
  if (raw_.points == 3) {
    if (const auto proto = MakePrototype(raw_.p2, raw_.p1, raw_.p0)) {
      Learn(*proto);
    } else {
      ++stats_.at_rest;
      smoothing_.clear();  // the buffer averages consecutive prototypes only
    }
  }
  next_.reset();
  return true;
}

std::optional<Prototype> Learner::Smoothed() const {
  return AveragePrototypes(smoothing_, smoothing_weights_, params_.vector_average);
}

void Learner::Learn(const Prototype& proto) {
  // a few entries: shifting them costs less than a ring's index arithmetic
  if (smoothing_.size() == static_cast<size_t>(params_.smoothing))
    smoothing_.erase(smoothing_.begin());
  smoothing_.push_back(proto);
  if (smoothing_.size() < static_cast<size_t>(params_.smoothing)) return;
  const auto avg = Smoothed();
  if (!avg) return;
  delay_.push_back(*avg);
  if (delay_.size() > static_cast<size_t>(params_.delay)) {
    const Prototype out = delay_.front();
    delay_.pop_front();
    Store(out);
  }
}

double Learner::Retention(double blends) const {
  // eq 14, at most retention_cap x max_prototypes samples: a full memory keeps what was played
  // of late, not a loop left minutes ago (Learner.AFullMemoryMovesToTheLoopPlayedNow)
  const double r = RetentionPeriod(params_, blends);
  return params_.retention_cap > 0 ? std::min(r, params_.retention_cap * params_.max_prototypes)
                                   : r;
}

void Learner::Store(const Prototype& proto) {
  if (!memory_.Inside(proto.p)) {
    ++stats_.outside;
    return;
  }
  const Vec3 u = (params_.literal_match ? proto.v : proto.VIn()).normalized();
  const SearchResult r = memory_.Search(proto.p, u, Bounds::kMerge, params_.search_budget);
  ++stats_.searches;
  if (r.cut) ++stats_.cut;
  const uint64_t clock = stats_.samples;
  if (r.Found()) {
    const StoredPrototype old = memory_.Get(r.slot);
    // eqs 12-13: the stored prototype already incorporates blends + 1 samples
    const double D = BlendDenominator(params_, old.blends + 1.0);
    const Prototype pair[2] = {old.proto, proto};
    const double w[2] = {(D - 1.0) / D, 1.0 / D};
    const auto merged = AveragePrototypes(pair, w, params_.vector_average);
    if (merged && memory_.Inside(merged->p)) {
      const uint32_t blends = old.blends + 1;
      // eq 14: reinforcement extends the retention
      const auto retention = static_cast<uint64_t>(std::llround(Retention(blends)));
      memory_.Update(r.slot, *merged, blends, clock + retention);
      ++stats_.blended;
      return;
    }
  }
  // R(0) = 0: a new prototype is the first to go when memory is full
  memory_.Insert(proto, clock + static_cast<uint64_t>(std::llround(Retention(0))));
  ++stats_.inserted;
}

size_t Learner::MemoryBytes() const {
  return sizeof(*this) + memory_.MemoryBytes() - sizeof(memory_) +
         (smoothing_.size() + delay_.size()) * sizeof(Prototype) +
         smoothing_weights_.capacity() * sizeof(double);
}

bool Learner::operator==(const Learner& o) const {
  return params_ == o.params_ && stats_ == o.stats_ && raw_ == o.raw_ && x_ == o.x_ && v_ == o.v_ &&
         v_prev_ == o.v_prev_ && tracked_ == o.tracked_ && memory_err_ == o.memory_err_ &&
         extrap_err_ == o.extrap_err_ && veto_ == o.veto_ && next_ == o.next_ &&
         std::equal(smoothing_.begin(), smoothing_.end(), o.smoothing_.begin(),
                    o.smoothing_.end()) &&
         std::equal(delay_.begin(), delay_.end(), o.delay_.begin(), o.delay_.end()) &&
         memory_ == o.memory_;
}

}  // namespace sticky::learning
