// bench_game: what a whole game costs on one core, and how much of it is Bullet. See RESULTS.md.
//
//   ./build/bin/bench_game                       paper-session, 300 s (150,000 steps), 3 reps
//   ./build/bin/bench_game --reps 5 --seconds 60 --scenario circle
//
// Plain main() and steady_clock (one iteration is a 5 s game; Google Benchmark adds nothing).
// One thread; Bullet runs single-threaded here. About 2 minutes with the defaults. Rows:
//
//  (a)  game      game::Session built from assets/robots/humanoid.urdf and the scenario the way
//                 `sticky-hands play` builds it, Step()ped `steps` times. Wall time of the steps
//                 only (construction reported apart); RTF = simulated seconds / wall.
//  (b)  replay    the barest loop with the same bodies, joint limits, contact and trajectory:
//                 the torques and partner targets (a) applied, recorded step by step, are fed
//                 back into a fresh world at the same start: SetJointTorques, SetTarget,
//                 ApplyCoupling, World::Step, nothing else. Bullet is deterministic, so the
//                 replay ends bit for bit where the game ended (checked). (a)/(b) - 1 is the
//                 overhead of everything else: the controller (Jacobian, impedance, null
//                 space, gaze, safety), the learner, the partner's script and tremor, reading
//                 the state and frames, MeasureContact and the session's totals.
//  (a') (b')      the same with PartnerParams::friction_anchor = false (the game uses the
//                 anchors on purpose: without them the contact creeps off the palm).
//  hold           an open-ended bare loop that needs no recording: the robot at its rest
//                 posture held by gravity compensation (Kinematics::GravityCompensation from
//                 the world's frames, every step) plus J^T of the partner's push and a weak
//                 joint PD, the partner's hand pressing `push` N on the palm centre from a
//                 fixed target; with and without anchors, and without joint limits.
//  (c)  breakdown a copy of Session::Step's loop with steady_clock around its parts (state and
//                 frames, Controller::Update, partner script + tremor, World::Step with the
//                 torques and coupling, MeasureContact); it is checked to end bit for bit where
//                 Session ends. The learner's share is estimated from Update's time on the
//                 10 Hz cycles on which the learner ran against the others.
//
//  interleaved    (a) against (b), (a') against (b'), (b) against (b') in one process, the two
//                 loops alternating every 500 steps: the ratios that a slow spell of a shared
//                 machine cannot skew (the separate runs' ratios can be off by 20% here). The
//                 overhead target is judged on (a) | (b).
//
// The reps run the rows in turn (game, replay, holds, pairs, then again); medians and minima
// over the reps. Exit status 1 if a bit-for-bit check fails.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <time.h>

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <Eigen/Core>

#include "sticky/control/controller.h"
#include "sticky/control/params.h"
#include "sticky/game/session.h"
#include "sticky/robot/kinematics.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scenarios/partner_script.h"
#include "sticky/scenarios/scenario.h"
#include "sticky/sim/contact.h"
#include "sticky/sim/partner.h"
#include "sticky/sim/world.h"

namespace {

using namespace sticky;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// this thread's CPU time (s): less disturbed than the wall by other processes on the machine
double ThreadCpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Options {
  int reps = 3;
  double seconds = 0;  // 0: the scenario's
  std::string scenario = "paper-session";
};

struct Setup {
  robot::RobotModel model;
  game::SessionConfig on, off;  // friction anchors on (the game's) and off
  uint64_t steps = 0;
  double seconds = 0;  // simulated
};

// the scenario's [set] as `sticky-hands play` applies it: `variant` first, then the others
void ApplySets(const scenarios::Scenario& s, game::SessionConfig* cfg) {
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& [name, value] : s.set) {
      if ((name == "variant") != (pass == 0)) continue;
      if (control::IsControlParam(name))
        cfg->control.Set(name, value);
      else
        cfg->learner.Set(name, value);
    }
}

Setup MakeSetup(const Options& opt) {
  const char* env = std::getenv("STICKY_ASSETS");
  const std::string assets = env && *env ? env : STICKY_ASSETS_DIR;
  const scenarios::Scenario scenario =
      scenarios::LoadScenario(scenarios::ResolveScenario(opt.scenario, assets + "/scenarios"));
  Setup su{robot::RobotModel::Load(assets + "/robots/humanoid.urdf"), {}, {}, 0, 0};
  su.on.scenario = scenario;
  su.on.seed = scenario.seed;
  ApplySets(scenario, &su.on);
  su.off = su.on;
  su.off.partner.friction_anchor = false;
  su.seconds = opt.seconds > 0 ? opt.seconds : scenario.seconds;
  su.steps = static_cast<uint64_t>(std::llround(su.seconds / sim::WorldParams{}.dt));
  return su;
}

// where a run ended, to check that two loops did the same thing bit for bit
struct EndState {
  Eigen::VectorXd q, qd;
  Eigen::Vector3d p, v;  // the partner's hand
  bool operator==(const EndState& o) const {
    return q == o.q && qd == o.qd && p == o.p && v == o.v;
  }
};
EndState End(const sim::World& world, const sim::PartnerHand& hand) {
  return {world.JointPositions(), world.JointVelocities(), hand.Position(), hand.Velocity()};
}

struct Run {
  double wall = 0;       // s, the steps only
  double cpu = 0;        // s, this thread's CPU time over the steps
  double construct = 0;  // s
  double contact = 0;    // fraction of the sampled steps in contact
  double points = 0;     // mean manifold points on the partner's hand (each: 3 solver rows)
};

// the contact points of every manifold that holds the partner's hand, pushing or not: the
// solver makes a normal and two friction rows of each
int ManifoldPoints(sim::World& world, const sim::PartnerHand& hand) {
  btDispatcher* d = world.BulletWorld().getDispatcher();
  int points = 0;
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
    if (pm->getBody0() == &hand.Body() || pm->getBody1() == &hand.Body())
      points += pm->getNumContacts();
  }
  return points;
}

// tallies contact readings, sampled every kSampleEvery steps in every loop alike
constexpr uint64_t kSampleEvery = 50;
struct ContactTally {
  uint64_t n = 0, in = 0, points = 0;
  void Add(sim::World& world, const sim::PartnerHand& hand, const sim::ContactReading& c) {
    ++n;
    in += c.in_contact ? 1 : 0;
    points += static_cast<uint64_t>(ManifoldPoints(world, hand));
  }
  void Into(Run* r) const {
    r->contact = n ? static_cast<double>(in) / static_cast<double>(n) : 0.0;
    r->points = n ? static_cast<double>(points) / static_cast<double>(n) : 0.0;
  }
};

// (a): the game as `sticky-hands play` runs it, minus the log file
Run RunGame(const Setup& su, const game::SessionConfig& cfg, EndState* end) {
  Run r;
  const auto t0 = Clock::now();
  game::Session s(su.model, cfg);
  ContactTally tally;
  const double c1 = ThreadCpu();
  const auto t1 = Clock::now();
  for (uint64_t k = 0; k < su.steps; ++k) {
    s.Step();
    if (k % kSampleEvery == kSampleEvery - 1) tally.Add(s.World(), s.Hand(), s.Contact());
  }
  const auto t2 = Clock::now();
  r.cpu = ThreadCpu() - c1;
  r.construct = Seconds(t0, t1);
  r.wall = Seconds(t1, t2);
  tally.Into(&r);
  if (end) *end = End(s.World(), s.Hand());
  return r;
}

// what the game applied at each step: the joint torques and the coupling's target
struct Recording {
  int dofs = 0;
  std::vector<double> tau;  // steps x dofs
  std::vector<Eigen::Vector3d> p, v;
};

// (c): the parts of one step, summed over the run (s)
struct Breakdown {
  double state = 0, control = 0, partner = 0, step = 0, contact = 0, total = 0;
  double update_learn = 0, update_other = 0;  // Update's time on learner cycles and on others
  uint64_t learn_cycles = 0, steps = 0;
};

// (c): Session::Step's loop, copied with clocks around its parts (the session's totals and
// log window left out); records what it applies for the replay. The Session supplies the world,
// hand and controller exactly as it builds them; its own script and tremor are never stepped,
// so this loop runs its own from the same scenario and seed.
Breakdown RunTimedCopy(const Setup& su, const game::SessionConfig& cfg, Recording* rec,
                       EndState* end) {
  game::Session s(su.model, cfg);
  sim::World& world = s.World();
  sim::PartnerHand& hand = s.Hand();
  control::Controller& controller = s.Controller();
  const game::SessionConfig& c = s.Config();
  scenarios::PartnerScript script(c.scenario, c.partner.radius, c.partner.stiffness, c.partner_csv);
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Vector3d tremor = Eigen::Vector3d::Zero();
  constexpr double kTremorTau = 0.2;  // s, SessionConfig::tremor's low-pass
  const int palm = su.model.LinkIndex("l_palm"), center = su.model.LinkIndex("l_palm_center");
  const int n = su.model.NumDofs();
  rec->dofs = n;
  rec->tau.resize(su.steps * static_cast<size_t>(n));
  rec->p.resize(su.steps);
  rec->v.resize(su.steps);

  Breakdown b;
  robot::LinkFrames X;
  Eigen::VectorXd q, qd;
  sim::ContactReading contact;
  for (uint64_t k = 0; k < su.steps; ++k) {
    const auto t0 = Clock::now();
    const double t = world.Time(), dt = world.Params().dt;
    world.Frames(&X);
    world.JointPositions(&q);
    world.JointVelocities(&qd);
    const auto t1 = Clock::now();
    const Eigen::VectorXd& tau = controller.Update(t, q, qd, X, c.scenario.stance.face);
    const control::ControlStatus& st = controller.Status();
    const auto t2 = Clock::now();
    const Eigen::Isometry3d& X_WC = X[static_cast<size_t>(center)];
    scenarios::PartnerSense sense;
    sense.t = t;
    sense.palm_W = X_WC.translation();
    sense.normal_W = X_WC.linear().col(2);
    sense.palm_v_W = st.hand_v;
    sense.hand_W = hand.Position();
    sense.hand_v_W = hand.Velocity();
    sense.in_contact = contact.in_contact;
    const scenarios::PartnerCommand command = script.Step(sense, dt);
    if (c.tremor > 0) {
      const double a = dt / kTremorTau;
      const double drive = c.tremor * std::sqrt(a * (2.0 - a));
      for (int i = 0; i < 3; ++i) tremor(i) += -a * tremor(i) + drive * gauss(rng);
    }
    hand.SetTarget(command.p_WT + tremor, command.v_WT);
    const auto t3 = Clock::now();
    world.SetJointTorques(tau);
    hand.ApplyCoupling();
    world.Step();
    const auto t4 = Clock::now();
    contact = sim::MeasureContact(world, palm, hand);
    const auto t5 = Clock::now();

    std::copy(tau.data(), tau.data() + n, rec->tau.data() + k * static_cast<size_t>(n));
    rec->p[k] = hand.Target();
    rec->v[k] = hand.TargetVelocity();
    b.state += Seconds(t0, t1);
    b.control += Seconds(t1, t2);
    b.partner += Seconds(t2, t3);
    b.step += Seconds(t3, t4);
    b.contact += Seconds(t4, t5);
    b.total += Seconds(t0, t5);
    if (st.learned) {
      b.update_learn += Seconds(t1, t2);
      ++b.learn_cycles;
    } else {
      b.update_other += Seconds(t1, t2);
    }
  }
  b.steps = su.steps;
  *end = End(world, hand);
  return b;
}

// (b)'s loop: a world built as the game's (by a Session that is never stepped), fed the recording
class Replayer {
 public:
  Replayer(const Setup& su, const game::SessionConfig& cfg, const Recording& rec)
      : s_(su.model, cfg), rec_(rec), tau_(rec.dofs) {}
  // the recorded torques and target of step k, nothing else
  void Step(uint64_t k) {
    tau_ = Eigen::Map<const Eigen::VectorXd>(rec_.tau.data() + k * static_cast<size_t>(rec_.dofs),
                                             rec_.dofs);
    s_.World().SetJointTorques(tau_);
    s_.Hand().SetTarget(rec_.p[k], rec_.v[k]);
    s_.Hand().ApplyCoupling();
    s_.World().Step();
  }
  sim::World& World() { return s_.World(); }
  sim::PartnerHand& Hand() { return s_.Hand(); }

 private:
  game::Session s_;
  const Recording& rec_;
  Eigen::VectorXd tau_;
};

// (b): the replay alone
Run RunReplay(const Setup& su, const game::SessionConfig& cfg, const Recording& rec,
              EndState* end) {
  Run r;
  const auto t0 = Clock::now();
  Replayer replay(su, cfg, rec);
  const int palm = su.model.LinkIndex("l_palm");
  ContactTally tally;
  const double c1 = ThreadCpu();
  const auto t1 = Clock::now();
  for (uint64_t k = 0; k < su.steps; ++k) {
    replay.Step(k);
    if (k % kSampleEvery == kSampleEvery - 1)
      tally.Add(replay.World(), replay.Hand(),
                sim::MeasureContact(replay.World(), palm, replay.Hand()));
  }
  const auto t2 = Clock::now();
  r.cpu = ThreadCpu() - c1;
  r.construct = Seconds(t0, t1);
  r.wall = Seconds(t1, t2);
  tally.Into(&r);
  *end = End(replay.World(), replay.Hand());
  return r;
}

// two loops in one process, stepped alternately in chunks of kChunk steps (which goes first
// alternating too), each chunk timed: a slow spell of the machine hits both alike. Returns the
// wall seconds of each.
constexpr uint64_t kChunk = 500;
template <class F, class G>
std::pair<double, double> Interleave(uint64_t steps, F&& first, G&& second) {
  double a = 0, b = 0;
  for (uint64_t k0 = 0, chunk = 0; k0 < steps; k0 += kChunk, ++chunk) {
    const uint64_t k1 = std::min(steps, k0 + kChunk);
    for (int turn = 0; turn < 2; ++turn) {
      const bool run_first = (turn == 0) == (chunk % 2 == 0);
      const auto t0 = Clock::now();
      for (uint64_t k = k0; k < k1; ++k) run_first ? first(k) : second(k);
      (run_first ? a : b) += Seconds(t0, Clock::now());
    }
  }
  return {a, b};
}

// (a) against (b), interleaved
std::pair<double, double> GameAgainstReplay(const Setup& su, const game::SessionConfig& cfg,
                                            const Recording& rec) {
  game::Session game(su.model, cfg);
  Replayer replay(su, cfg, rec);
  return Interleave(
      su.steps, [&](uint64_t) { game.Step(); }, [&](uint64_t k) { replay.Step(k); });
}

// (b) against (b'), interleaved: what the anchors cost in the bare loop
std::pair<double, double> ReplayAgainstReplay(const Setup& su, const Recording& on,
                                              const Recording& off) {
  Replayer a(su, su.on, on), b(su, su.off, off);
  return Interleave(
      su.steps, [&](uint64_t k) { a.Step(k); }, [&](uint64_t k) { b.Step(k); });
}

// hold: gravity compensation + J^T of the push + a weak joint PD at the rest posture, the
// partner pressing from a fixed target; returns the largest joint deviation in *drift
Run RunHold(const Setup& su, const Eigen::VectorXd& q_rest, bool anchors, bool limits,
            double* drift) {
  constexpr double kp = 5.0, kd = 0.05;  // N m/rad, N m s/rad: kd dt / I <= 0.1 at I = 1e-3
  Run r;
  const auto t0 = Clock::now();
  sim::WorldParams wp;
  wp.joint_limits = limits;
  sim::World world(su.model, wp);
  const int n = su.model.NumDofs();
  world.SetJointState(q_rest, Eigen::VectorXd::Zero(n));
  const int palm = su.model.LinkIndex("l_palm"), center = su.model.LinkIndex("l_palm_center");
  robot::LinkFrames X;
  world.Frames(&X);
  const Eigen::Vector3d p_WC = X[static_cast<size_t>(center)].translation();
  const Eigen::Vector3d n_W = X[static_cast<size_t>(center)].linear().col(2);
  sim::PartnerParams pp = su.on.partner;
  pp.friction_anchor = anchors;
  sim::PartnerHand hand(world, p_WC + (pp.radius + 1e-4) * n_W, pp);
  const double push = su.on.scenario.push;
  hand.SetTarget(p_WC + (pp.radius - push / pp.stiffness) * n_W);
  const robot::Kinematics kin(su.model);
  robot::Jacobian J;
  Eigen::VectorXd q, qd, tau(n);
  ContactTally tally;
  double worst = 0;
  const double c1 = ThreadCpu();
  const auto t1 = Clock::now();
  for (uint64_t k = 0; k < su.steps; ++k) {
    world.Frames(&X);
    world.JointPositions(&q);
    world.JointVelocities(&qd);
    kin.PointJacobian(X, center, Eigen::Vector3d::Zero(), &J);
    kin.GravityCompensation(X, wp.gravity, &tau);
    tau += push * (J.topRows<3>().transpose() * X[static_cast<size_t>(center)].linear().col(2));
    tau += kp * (q_rest - q) - kd * qd;
    world.SetJointTorques(tau);
    hand.ApplyCoupling();
    world.Step();
    if (k % kSampleEvery == kSampleEvery - 1) {
      tally.Add(world, hand, sim::MeasureContact(world, palm, hand));
      worst = std::max(worst, (q - q_rest).cwiseAbs().maxCoeff());
    }
  }
  const auto t2 = Clock::now();
  r.cpu = ThreadCpu() - c1;
  r.construct = Seconds(t0, t1);
  r.wall = Seconds(t1, t2);
  tally.Into(&r);
  *drift = worst;
  return r;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}
double Min(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

// the runs of one row
struct Row {
  std::string name;
  std::vector<Run> runs;
  std::vector<double> Walls() const {
    std::vector<double> w;
    for (const Run& r : runs) w.push_back(r.wall);
    return w;
  }
  std::vector<double> Cpus() const {
    std::vector<double> w;
    for (const Run& r : runs) w.push_back(r.cpu);
    return w;
  }
};

void PrintHeader() {
  std::printf("\n%-32s %13s  %13s  %13s  %6s  %7s  %4s  %s\n", "", "wall s", "us/step", "RTF",
              "cpu us", "contact", "pts", "wall s per rep");
  std::printf("%-32s %6s %6s  %6s %6s  %6s %6s  %6s\n", "", "median", "min", "median", "min",
              "median", "best", "median");
}

void PrintRow(const Row& row, const Setup& su) {
  const std::vector<double> w = row.Walls();
  const double med = Median(w), best = Min(w);
  const double us = 1e6 / static_cast<double>(su.steps);
  std::string all;
  for (double x : w) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.2f", all.empty() ? "" : " ", x);
    all += buf;
  }
  std::printf("%-32s %6.2f %6.2f  %6.2f %6.2f  %6.1f %6.1f  %6.2f  %6.1f%%  %4.2f  [%s]\n",
              row.name.c_str(), med, best, med * us, best * us, su.seconds / med, su.seconds / best,
              Median(row.Cpus()) * us, 100.0 * row.runs.front().contact, row.runs.front().points,
              all.c_str());
}

double ClockOverheadNs() {
  constexpr int n = 100000;
  double best = 1e30;
  for (int batch = 0; batch < 10; ++batch) {
    const auto t0 = Clock::now();
    Clock::rep sink = 0;
    for (int i = 0; i < n; ++i) sink += Clock::now().time_since_epoch().count() & 1;
    const double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / n;
    if (sink >= 0) best = std::min(best, ns);
  }
  return best;
}

int Usage() {
  std::fprintf(stderr, "usage: bench_game [--reps N] [--seconds S] [--scenario NAME|FILE]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return Usage();
    if (a == "--reps")
      opt.reps = std::max(1, std::atoi(argv[++i]));
    else if (a == "--seconds")
      opt.seconds = std::atof(argv[++i]);
    else if (a == "--scenario")
      opt.scenario = argv[++i];
    else
      return Usage();
  }
  const Setup su = MakeSetup(opt);
  std::printf("bench_game: %s, %.0f s simulated = %llu steps of %.0f ms, %d reps, one thread\n",
              su.on.scenario.name.c_str(), su.seconds, static_cast<unsigned long long>(su.steps),
              1e3 * sim::WorldParams{}.dt, opt.reps);
  std::fflush(stdout);

  Eigen::VectorXd q_rest;
  {
    const game::Session s(su.model, su.on);
    q_rest = s.RestPosture();
  }
  Row game_on{"(a)  game, friction anchors", {}}, replay_on{"(b)  replay of (a)", {}};
  Row game_off{"(a') game, no friction anchors", {}}, replay_off{"(b') replay of (a')", {}};
  Row hold_on{"hold, anchors", {}}, hold_off{"hold, no anchors", {}};
  Row hold_free{"hold, anchors, no joint limits", {}};
  Row game_branches{"(c)  game, branch bodies", {}};
  game::SessionConfig branches = su.on;
  branches.world.branch_bodies = true;
  EndState game_end_branches;
  Recording rec_on, rec_off;
  Breakdown br;
  EndState game_end_on, game_end_off, copy_end, end;
  bool copy_ok = true, replay_ok = true;
  double drift_on = 0, drift_off = 0, drift_free = 0;
  std::vector<std::pair<double, double>> pair_on, pair_off, pair_anchor;
  for (int rep = 0; rep < opt.reps; ++rep) {
    std::fprintf(stderr, "[rep %d/%d]\n", rep + 1, opt.reps);
    game_on.runs.push_back(RunGame(su, su.on, rep == 0 ? &game_end_on : &end));
    if (rep > 0) copy_ok = copy_ok && end == game_end_on;
    if (rep == 0) {
      br = RunTimedCopy(su, su.on, &rec_on, &copy_end);
      copy_ok = copy_ok && copy_end == game_end_on;
    }
    replay_on.runs.push_back(RunReplay(su, su.on, rec_on, &end));
    replay_ok = replay_ok && end == game_end_on;
    game_off.runs.push_back(RunGame(su, su.off, rep == 0 ? &game_end_off : &end));
    if (rep == 0) {
      RunTimedCopy(su, su.off, &rec_off, &copy_end);
      copy_ok = copy_ok && copy_end == game_end_off;
    }
    replay_off.runs.push_back(RunReplay(su, su.off, rec_off, &end));
    replay_ok = replay_ok && end == game_end_off;
    game_branches.runs.push_back(RunGame(su, branches, &game_end_branches));
    hold_on.runs.push_back(RunHold(su, q_rest, true, true, &drift_on));
    hold_off.runs.push_back(RunHold(su, q_rest, false, true, &drift_off));
    hold_free.runs.push_back(RunHold(su, q_rest, true, false, &drift_free));
    pair_on.push_back(GameAgainstReplay(su, su.on, rec_on));
    pair_off.push_back(GameAgainstReplay(su, su.off, rec_off));
    pair_anchor.push_back(ReplayAgainstReplay(su, rec_on, rec_off));
  }

  PrintHeader();
  for (const Row* r : {&game_on, &replay_on, &game_off, &replay_off, &game_branches, &hold_on,
                       &hold_off, &hold_free})
    PrintRow(*r, su);
  const double a = Median(game_on.Walls()), b = Median(replay_on.Walls());
  const double a_min = Min(game_on.Walls()), b_min = Min(replay_on.Walls());
  const double a2 = Median(game_off.Walls()), b2 = Median(replay_off.Walls());
  std::printf(
      "\ninterleaved: both loops in one process, alternating every %llu steps; us per "
      "step, median of the reps (ratio: median of the per-rep ratios)\n",
      static_cast<unsigned long long>(kChunk));
  auto pair = [&](const char* name, const std::vector<std::pair<double, double>>& v) {
    std::vector<double> x, y, r;
    for (const auto& [p, q] : v) {
      x.push_back(p);
      y.push_back(q);
      r.push_back(p / q);
    }
    const double us = 1e6 / static_cast<double>(su.steps);
    std::printf("  %-34s %7.2f %7.2f   ratio %5.3f (reps %5.3f-%5.3f)\n", name, Median(x) * us,
                Median(y) * us, Median(r), Min(r), *std::max_element(r.begin(), r.end()));
    return Median(r);
  };
  const double over_i = pair("(a) game | (b) replay", pair_on) - 1.0;
  pair("(a') game | (b') replay, no anchors", pair_off);
  pair("(b) replay | (b') replay: anchors", pair_anchor);
  const double a_cpu = Median(game_on.Cpus()), b_cpu = Median(replay_on.Cpus());
  std::printf(
      "\noverhead (a)/(b) - 1:   %5.1f%% of medians, %5.1f%% of minima, %5.1f%% of CPU "
      "medians\n",
      100.0 * (a / b - 1.0), 100.0 * (a_min / b_min - 1.0), 100.0 * (a_cpu / b_cpu - 1.0));
  std::printf("overhead (a')/(b') - 1: %5.1f%% of medians\n", 100.0 * (a2 / b2 - 1.0));
  std::printf("friction anchors cost:  game %.2fx, replay %.2fx, hold %.2fx (medians)\n", a / a2,
              b / b2, Median(hold_on.Walls()) / Median(hold_off.Walls()));
  std::printf("branch bodies:          game %.2fx the time (medians)\n",
              Median(game_branches.Walls()) / a);
  std::printf("joint limits cost:      hold %.2fx\n",
              Median(hold_on.Walls()) / Median(hold_free.Walls()));
  std::printf("construction:           game %.0f ms, replay %.0f ms (first rep)\n",
              1e3 * game_on.runs.front().construct, 1e3 * replay_on.runs.front().construct);
  std::printf("hold drift:             largest |q - q_rest| %.1e / %.1e / %.1e rad\n", drift_on,
              drift_off, drift_free);

  const double us = 1e6 / static_cast<double>(br.steps);
  const double learn_mean = br.learn_cycles ? br.update_learn / br.learn_cycles : 0.0;
  const double other_mean = br.update_other / static_cast<double>(br.steps - br.learn_cycles);
  const double learner = (learn_mean - other_mean) * static_cast<double>(br.learn_cycles);
  std::printf(
      "\n(c) breakdown of a game step (a copy of Session::Step's loop, anchors on, first "
      "rep; steady_clock, %.0f ns per now(), 6 per step)\n",
      ClockOverheadNs());
  auto part = [&](const char* name, double sec) {
    std::printf("  %-48s %7.2f us  %5.1f%%\n", name, sec * us, 100.0 * sec / br.total);
  };
  part("state: World::Frames, JointPositions/Velocities", br.state);
  part("Controller::Update", br.control);
  part("  of which the learner (10 Hz cycles, est.)", learner);
  part("partner script + tremor + SetTarget", br.partner);
  part("World::Step (+ SetJointTorques, ApplyCoupling)", br.step);
  part("MeasureContact", br.contact);
  part("total", br.total);
  std::printf("  Update: %.1f us on the %llu learner cycles, %.1f us on the others\n",
              1e6 * learn_mean, static_cast<unsigned long long>(br.learn_cycles), 1e6 * other_mean);
  std::printf("  overhead within this run, (total - World::Step) / World::Step: %.1f%%\n",
              100.0 * (br.total - br.step) / br.step);

  std::printf(
      "\nchecks: the timed copy ends where Session ends: %s; the replays end where the "
      "games end: %s\n",
      copy_ok ? "yes" : "NO", replay_ok ? "yes" : "NO");
  const double rtf = su.seconds / a;
  std::printf(
      "targets: RTF >= 120 on one core: %.0f (median of (a)), %s; overhead of controller, "
      "learner and script <= 30%%: %.0f%% (interleaved (a)/(b)), %s\n",
      rtf, rtf >= 120 ? "met" : "NOT met", 100.0 * over_i, over_i <= 0.30 ? "met" : "NOT met");
  return copy_ok && replay_ok ? 0 : 1;
}
