#include "sticky/robot/ik.h"

#include <algorithm>
#include <cassert>
#include <random>
#include <vector>

#include <Eigen/Cholesky>

namespace sticky::robot {

Ik::Ik(const RobotModel& model, const IkParams& params)
    : model_(model), kin_(model), params_(params) {
  lower_ = model.LowerLimits().array() + params.limit_margin;
  upper_ = model.UpperLimits().array() - params.limit_margin;
  for (int k = 0; k < model.NumDofs(); ++k)
    if (lower_(k) > upper_(k)) lower_(k) = upper_(k) = 0.5 * (lower_(k) + upper_(k));
}

double Ik::Clearance(int link, const Eigen::VectorXd& q) const {
  const Eigen::VectorXd lo = model_.LowerLimits(), hi = model_.UpperLimits();
  double c = 0.5;
  for (int k : model_.ChainDofs(link)) {
    const double range = hi(k) - lo(k);
    if (range <= 0) continue;
    c = std::min(c, std::min(q(k) - lo(k), hi(k) - q(k)) / range);
  }
  return c;
}

IkResult Ik::SolveComfortable(const IkTarget& target, const Eigen::VectorXd& q_seed, int starts,
                              double normal_tolerance) const {
  const std::vector<int> chain = model_.ChainDofs(target.link);
  std::mt19937_64 rng(0xc0f7);
  IkResult best;
  double best_clearance = -1.0;
  int iterations = 0;
  for (int s = 0; s <= starts; ++s) {
    Eigen::VectorXd q0 = q_seed;
    if (s > 0)
      for (int k : chain) q0(k) = std::uniform_real_distribution<double>(lower_(k), upper_(k))(rng);
    IkResult r = SolveLocal(target, q0);
    iterations += r.iterations;
    const bool ok = r.reached && (target.normal_weight <= 0 || r.normal_error <= normal_tolerance);
    if (!ok) continue;
    const double c = Clearance(target.link, r.q);
    if (c > best_clearance) {
      best_clearance = c;
      best = r;
    }
  }
  if (best_clearance < 0) return Solve(target, q_seed);
  best.iterations = iterations;
  best.starts = starts + 1;
  return best;
}

IkResult Ik::Solve(const IkTarget& target, const Eigen::VectorXd& q_seed) const {
  IkResult best = SolveLocal(target, q_seed);
  best.starts = 1;
  if (best.reached || params_.restarts <= 0) return best;
  auto cost = [&](const IkResult& r) {
    const double n = target.normal_weight * r.normal_error;
    return r.position_error * r.position_error + n * n;
  };
  const std::vector<int> chain = model_.ChainDofs(target.link);
  std::mt19937_64 rng(0x5eed);
  int iterations = best.iterations;
  for (int s = 0; s < params_.restarts && !best.reached; ++s) {
    Eigen::VectorXd q0 = q_seed;
    for (int k : chain) q0(k) = std::uniform_real_distribution<double>(lower_(k), upper_(k))(rng);
    IkResult r = SolveLocal(target, q0);
    iterations += r.iterations;
    // a clear improvement only: the warm start's posture is the continuous one
    if (cost(r) < cost(best) - 1e-12) {
      r.starts = best.starts;
      best = r;
    }
    ++best.starts;
  }
  best.iterations = iterations;
  return best;
}

IkResult Ik::SolveLocal(const IkTarget& target, const Eigen::VectorXd& q_seed) const {
  assert(q_seed.size() == model_.NumDofs());
  assert(target.link >= 0 && target.link < model_.NumLinks());
  const std::vector<int> chain = model_.ChainDofs(target.link);
  const int n = static_cast<int>(chain.size());
  const bool with_normal = target.normal_weight > 0.0;
  const int m = with_normal ? 6 : 3;
  const double w = target.normal_weight;

  // the task residual e (target minus current) at q
  LinkFrames X_WL;
  auto residual = [&](const Eigen::VectorXd& q, Eigen::VectorXd* e) {
    kin_.Forward(q, &X_WL);
    const Eigen::Isometry3d& X_WB = X_WL[static_cast<size_t>(target.link)];
    e->resize(m);
    e->head<3>() = target.p_WT - X_WB * target.p_LP;
    if (with_normal) e->tail<3>() = w * (target.n_WT - X_WB.linear() * target.n_L);
  };

  IkResult r;
  r.q = q_seed.cwiseMax(lower_).cwiseMin(upper_);
  Eigen::VectorXd e, e_try, q_try;
  residual(r.q, &e);
  double cost = e.squaredNorm();
  double lambda = params_.damping;
  Jacobian J;
  Eigen::MatrixXd Jt(m, n);
  Eigen::VectorXd dq(n);
  std::vector<bool> free(static_cast<size_t>(n));

  bool stationary = false;
  for (r.iterations = 0; r.iterations < params_.max_iterations && !stationary; ++r.iterations) {
    if (e.head<3>().norm() < params_.tolerance &&
        (!with_normal || e.tail<3>().norm() < params_.tolerance))
      break;
    // task Jacobian over the chain: position rows, then d(w n)/dq = -w [n]x J_omega
    kin_.PointJacobian(X_WL, target.link, target.p_LP, &J);
    const Eigen::Vector3d n_W = X_WL[static_cast<size_t>(target.link)].linear() * target.n_L;
    for (int c = 0; c < n; ++c) {
      const auto col = J.col(chain[static_cast<size_t>(c)]);
      Jt.col(c).head<3>() = col.head<3>();
      if (with_normal) Jt.col(c).tail<3>() = -w * n_W.cross(col.tail<3>().eval());
    }

    bool accepted = false;
    while (!accepted) {
      // DLS step over the free joints; a joint on the box that the step pushes out is
      // frozen and the step recomputed without it
      std::fill(free.begin(), free.end(), true);
      for (int pass = 0; pass <= n; ++pass) {
        Eigen::MatrixXd Jf = Jt;
        for (int c = 0; c < n; ++c)
          if (!free[static_cast<size_t>(c)]) Jf.col(c).setZero();
        Eigen::MatrixXd A = Jf * Jf.transpose();
        A.diagonal().array() += lambda * lambda;
        dq = Jf.transpose() * A.ldlt().solve(e);
        bool changed = false;
        for (int c = 0; c < n; ++c) {
          const int k = chain[static_cast<size_t>(c)];
          if (!free[static_cast<size_t>(c)]) continue;
          if ((r.q(k) <= lower_(k) && dq(c) < 0.0) || (r.q(k) >= upper_(k) && dq(c) > 0.0)) {
            free[static_cast<size_t>(c)] = false;
            changed = true;
          }
        }
        if (!changed) break;
      }
      const double biggest = dq.cwiseAbs().maxCoeff();
      if (biggest > params_.max_step) dq *= params_.max_step / biggest;

      q_try = r.q;
      for (int c = 0; c < n; ++c) {
        const int k = chain[static_cast<size_t>(c)];
        q_try(k) = std::clamp(r.q(k) + dq(c), lower_(k), upper_(k));
      }
      residual(q_try, &e_try);
      const double cost_try = e_try.squaredNorm();
      if (cost_try < cost) {
        accepted = true;
        const double gain = cost - cost_try;
        const double moved = (q_try - r.q).cwiseAbs().maxCoeff();
        r.q = q_try;
        e = e_try;
        cost = cost_try;
        lambda = std::max(lambda / 3.0, params_.min_damping);
        // stationary: no more progress worth an iteration
        if (moved < 1e-12 || gain < 1e-16 * (1.0 + cost)) stationary = true;
      } else {
        lambda *= 4.0;
        if (lambda > params_.max_damping) break;  // no descent step left: stationary
      }
    }
    if (!accepted) break;
  }
  r.position_error = e.head<3>().norm();
  if (with_normal) r.normal_error = e.tail<3>().norm() / w;
  r.reached = r.position_error < params_.tolerance;
  return r;
}

}  // namespace sticky::robot
