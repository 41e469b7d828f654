#include "sticky/learning/learner.h"

#include <algorithm>
#include <cmath>

namespace sticky::learning {

Learner::Learner(const LearnerParams& params)
    : params_((params.Validate(), params)),
      memory_(params_),
      smoothing_weights_(SmoothingWeights(params_.smoothing, params_.sg_smoothing)) {}

void Learner::SetParams(const LearnerParams& p) {
  p.Validate();
  for (const char* name : {"voxel", "grid", "center_x", "center_y", "center_z", "mp", "ma",
                           "mp_merge", "ma_merge", "smoothing", "delay", "max_prototypes",
                           "literal_match"})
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

Prediction Learner::Step(const TrajectoryState& s) {
  Prediction out;
  out.p = s.p0;
  if (s.points < 2) return out;
  const Vec3 step = s.p0 - s.p1;
  const double len = step.norm();
  if (!(len >= kMinStep)) return out;  // at rest: no direction to follow
  const Vec3 u = step / len;

  // the paper searches with P'_{j-1} (position p'_{j-1}); the project with p'_j
  const Vec3& query = params_.literal_match ? s.p1 : s.p0;
  const SearchResult r = memory_.Search(query, u, Bounds::kPredict, params_.search_budget);
  ++stats_.searches;
  if (r.cut) ++stats_.cut;

  if (r.found()) {
    const Prototype P = memory_.Get(r.slot).proto;
    const double vi = P.v.norm();
    // eq 7: the speed, blended toward the stored speed
    const double s_j = (1.0 - params_.gv) * P.a * len + params_.gv * vi;
    // the bend per sample, scaled to keep the curvature when the speed differs (9.4)
    const Quat T = params_.bend_scale && vi >= kMinStep ? ScaleRotation(P.T, s_j / vi) : P.T;
    const Vec3 nominal = s_j * (T * u);
    // eq 6, plus the velocity damping of 9.5
    out.p = s.p0 + nominal + params_.gp * (P.p - s.p0) + params_.gd * (P.v - nominal);
    out.matched = true;
    out.slot = r.slot;
    out.d = r.d;
    return out;
  }

  // extrapolation with the trajectory's own latest prototype, g_p = 0
  Vec3 nominal = step;
  if (s.points >= 3) {
    if (const auto own = MakePrototype(s.p2, s.p1, s.p0)) {
      const double speed = params_.const_extrapolation
                               ? len
                               : ((1.0 - params_.gv) * own->a + params_.gv) * len;
      nominal = speed * (own->T * u);
    }
  }
  out.p = s.p0 + nominal;
  return out;
}

Prediction Learner::PredictNext() {
  if (!next_) next_ = Step(Start());
  return *next_;
}

std::vector<Prediction> Learner::Predict(int horizon) {
  std::vector<Prediction> out;
  if (stats_.samples == 0 || horizon <= 0) return out;
  out.reserve(static_cast<size_t>(horizon));
  TrajectoryState s = Start();
  for (int h = 1; h <= horizon; ++h) {
    const Prediction p = h == 1 ? PredictNext() : Step(s);
    out.push_back(p);
    s.p2 = s.p1;
    s.p1 = s.p0;
    s.p0 = p.p;
    s.points = std::min(s.points + 1, 3);
  }
  return out;
}

bool Learner::Observe(const Vec3& z) {
  if (!z.allFinite()) {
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

  // tracker: its prediction step is eqs 6-7 themselves, so fed its own prediction it is unchanged
  if (params_.tracker) {
    if (tracked_ == 0) {
      x_ = z;
      v_.setZero();
    } else if (tracked_ == 1) {
      v_ = z - x_;
      x_ = z;
    } else {
      const Vec3 pred = PredictNext().p;
      const Vec3 residual = z - pred;
      v_prev_ = v_;
      v_ = (pred - x_) + params_.tracker_beta * residual;
      x_ = pred + params_.tracker_alpha * residual;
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
  const std::vector<Prototype> buf(smoothing_.begin(), smoothing_.end());
  return AveragePrototypes(buf, smoothing_weights_, params_.vector_average);
}

void Learner::Learn(const Prototype& proto) {
  smoothing_.push_back(proto);
  if (smoothing_.size() > static_cast<size_t>(params_.smoothing)) smoothing_.pop_front();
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
  if (r.found()) {
    const StoredPrototype old = memory_.Get(r.slot);
    // eqs 12-13: the stored prototype already incorporates blends + 1 samples
    const double D = BlendDenominator(params_, old.blends + 1.0);
    const Prototype pair[2] = {old.proto, proto};
    const double w[2] = {(D - 1.0) / D, 1.0 / D};
    const auto merged = AveragePrototypes(pair, w, params_.vector_average);
    if (merged && memory_.Inside(merged->p)) {
      const uint32_t blends = old.blends + 1;
      // eq 14: reinforcement extends the retention
      const auto retention = static_cast<uint64_t>(std::llround(RetentionPeriod(params_, blends)));
      memory_.Update(r.slot, *merged, blends, clock + retention);
      ++stats_.blended;
      return;
    }
  }
  // R(0) = 0: a new prototype is the first to go when memory is full
  memory_.Insert(proto, clock + static_cast<uint64_t>(std::llround(RetentionPeriod(params_, 0))));
  ++stats_.inserted;
}

size_t Learner::MemoryBytes() const {
  return sizeof(*this) + memory_.MemoryBytes() - sizeof(memory_) +
         (smoothing_.size() + delay_.size()) * sizeof(Prototype) +
         smoothing_weights_.capacity() * sizeof(double);
}

bool Learner::operator==(const Learner& o) const {
  return params_ == o.params_ && stats_ == o.stats_ && raw_ == o.raw_ && x_ == o.x_ &&
         v_ == o.v_ && v_prev_ == o.v_prev_ && tracked_ == o.tracked_ &&
         std::equal(smoothing_.begin(), smoothing_.end(), o.smoothing_.begin(),
                    o.smoothing_.end()) &&
         std::equal(delay_.begin(), delay_.end(), o.delay_.begin(), o.delay_.end()) &&
         memory_ == o.memory_;
}

}  // namespace sticky::learning
