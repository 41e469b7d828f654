// One game of sticky hands: the robot in the Bullet world, its controller, the partner's hand
// driven by a scenario's script. The same loop serves `sticky-hands play`, the tests and the
// app; no GL, no window.
//
// Per step of the world: the controller reads the robot's state and sets its torques; the
// partner's script reads the palm and sets the coupling's target (plus a seeded tremor); Bullet
// steps; the true contact force is read from the manifolds. Every log_every steps a LogRow sums
// up the window.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sticky/control/controller.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scenarios/partner_script.h"
#include "sticky/scenarios/scenario.h"
#include "sticky/sim/contact.h"
#include "sticky/sim/partner.h"
#include "sticky/sim/world.h"

namespace sticky::game {

struct SessionConfig {
  scenarios::Scenario scenario;
  control::ControlParams control;
  learning::LearnerParams learner = GameLearnerParams();
  sim::PartnerParams partner;
  sim::WorldParams world;   ///< the physics (the game's: one multibody)
  std::string partner_csv;  ///< stands in for a scenario's empty csv field
  uint64_t seed = 1;
  /// The partner's tremor (m, per axis, standard deviation): a first-order low-passed
  /// Gaussian noise on its hand's target, from `seed`.
  double tremor = 0.001;
  int log_every = 50;  ///< steps per log row

  /// The learner's parameters for the game: the improved variant without its arbiter, and
  /// with firmer speed and direction damping (session.cpp says why). The arbiter scores
  /// memory against extrapolation on what comes next; when the robot leads, what comes next
  /// is its own prediction, so the arbiter locks in whichever predictor it used last, and a
  /// perturbation at the switch to following vetoes memory for good.
  static learning::LearnerParams GameLearnerParams();
};

/// Who moves the partner's hand: the scenario's script, or a user (the window's pointer).
enum class PartnerDriver { kScript, kUser };

/// One log row: the window of log_every steps that ends at t.
struct LogRow {
  double t = 0;
  Eigen::Vector3d hand = Eigen::Vector3d::Zero();       ///< palm centre at t
  Eigen::Vector3d partner = Eigen::Vector3d::Zero();    ///< the partner's hand (sphere centre)
  Eigen::Vector3d suggested = Eigen::Vector3d::Zero();  ///< the controller's suggested point
  double force_n = 0;  ///< mean true contact force over the window (N)
  double contact = 0;  ///< fraction of the window's steps in contact
  scenarios::PartnerMode partner_mode = scenarios::PartnerMode::kLead;
  bool matched = false;  ///< the latest learner prediction came from memory
  int knot_shift = 0;    ///< knot translations in the window
  control::GazeTarget gaze = control::GazeTarget::kHand;
  control::Mode mode = control::Mode::kPlaying;
  size_t prototypes = 0;
  double push = 0;  ///< the push the controller estimates from the offset (N)
};

/// The whole run so far.
struct Summary {
  double seconds = 0;  ///< simulated
  uint64_t steps = 0;
  double contact_fraction = 0;  ///< of all steps
  double force_mean_n = 0;      ///< over the steps in contact
  double force_rms_n = 0;       ///< over the steps in contact
  double force_max_n = 0;
  int knot_shifts = 0;
  int freezes = 0;
  int losses = 0;  ///< times the partner was lost
  size_t prototypes = 0;
  double matched_fraction = 0;  ///< learner steps whose prediction came from memory
  bool finite = true;           ///< no NaN or infinity in the state, ever
  /// The largest of each safety quantity while not frozen (to see the limits' margins).
  double peak_joint_error = 0, peak_hand_error = 0, peak_joint_speed = 0, peak_hand_speed = 0;
  std::vector<control::FreezeEvent> freeze_events;
};

class Session {
 public:
  /// Builds the world, places the robot at its rest posture (the posture IK: the palm at the
  /// first segment's centre, facing forward, far from the joint limits) and the partner's
  /// hand on the palm. Throws ScenarioError / io::InputError for a bad recording,
  /// core::ParamError for bad parameters. The model must outlive the session.
  Session(const robot::RobotModel& model, const SessionConfig& config);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// One step of the world's dt; true when it completed a log row (LastRow()).
  bool Step();
  double Time() const;
  const LogRow& LastRow() const { return row_; }
  Summary Summarize() const;

  const SessionConfig& Config() const { return config_; }
  control::Controller& Controller() { return *controller_; }
  const control::Controller& Controller() const { return *controller_; }
  sim::World& World() { return *world_; }
  const sim::World& World() const { return *world_; }
  sim::PartnerHand& Hand() { return *hand_; }
  const sim::PartnerHand& Hand() const { return *hand_; }
  const scenarios::PartnerCommand& Partner() const { return command_; }
  const sim::ContactReading& Contact() const { return contact_; }
  const Eigen::VectorXd& RestPosture() const { return q_rest_; }

  // --- the partner taken over by a user (the window's mouse); headless runs use none of it

  /// The user leads: the partner's hand is pulled toward `centre_W` (where the user wants the
  /// sphere's centre), pressing with the partner's push along the palm normal and keeping to
  /// the palm's middle as a scripted lead does: p_T = centre - n push / k + recentring. The pointer
  /// moves once a frame, the world steps many times a frame: the point the target follows
  /// tracks `centre_W` over kUserTau, at most kUserMaxSpeed fast and kUserMaxAccel quick, as a
  /// person's hand does (a jerk of the mouse is a fast lead, not a teleport; its velocity is
  /// that point's).
  /// From the script or from following, it starts at the centre the command held, at rest, so
  /// the hand does not jump. Drawn back off the palm, the point stops where the push has eased
  /// by kUserEase: the user's hand keeps the contact; nor does it draw the robot's palm
  /// beyond the arm's reach (less the offset and kUserReachMargin). A non-finite point is
  /// ignored.
  void UserLead(const Eigen::Vector3d& centre_W);
  /// The user lets go: the partner follows the robot (pressing lightly along the normal,
  /// yielding sideways) exactly as a scripted follow segment does, blended in over
  /// kUserBlend from holding the hand where it is.
  void UserFollow();
  /// The scenario drives the hand again from where its script is now (it kept its time while
  /// the user had the hand), blended in from the user's last command over kUserBlend, or
  /// longer when the script's hand is farther than kHandoverSpeed covers in that time.
  void ReturnToScript();
  PartnerDriver Driver() const { return driver_; }
  /// The user has the hand and leads (false: the user's partner follows, or the script drives).
  bool UserLeading() const { return driver_ == PartnerDriver::kUser && user_lead_; }
  /// Where the user last asked the hand's centre to be (UserLead), and the low-passed point.
  const Eigen::Vector3d& UserPoint() const { return user_point_; }
  const Eigen::Vector3d& UserFiltered() const { return user_filtered_; }

  /// The push (N) the partner presses with, the script's and the user's, from now on:
  /// [0, PartnerScript::kMaxPush], or < 0 for the scenario's own. core::ArgumentError for NaN
  /// or more.
  void SetPartnerPush(double push_n);
  /// The push of the segment running now (the override, or the scenario's).
  double PartnerPush() const;
  /// How fast the scenario's clock runs against the game's, (0, kMaxScenarioSpeed]: its paths
  /// go round faster or slower, its segments come sooner or later. 1 (the default) leaves a run
  /// bit-identical to one that never called this. core::ArgumentError out of range.
  void SetScenarioSpeed(double speed);
  double ScenarioSpeed() const { return scenario_speed_; }
  /// The scenario's own time (s): the game's time when its speed was always 1.
  double ScenarioTime() const;

  static constexpr double kUserTau = 0.05;      ///< s, the user point's tracking
  static constexpr double kUserMaxSpeed = 0.4;  ///< m/s, the user's hand at most
  static constexpr double kUserMaxAccel = 2.0;  ///< m/s^2, the user's hand at most
  /// drawn back, the user's hand eases its push by this share of it, and no further
  static constexpr double kUserEase = 0.5;
  /// m: the user's hand keeps the robot's palm this well within the arm's reach
  static constexpr double kUserReachMargin = 0.02;
  static constexpr double kUserBlend = 0.5;  ///< s, the handover to following or to the script
  static constexpr double kMaxScenarioSpeed = 4.0;
  /// m/s: the handover to the script crosses the gap to where its path has got no faster
  /// (about a taught circle's own speed)
  static constexpr double kHandoverSpeed = 0.1;

  /// The log's CSV header and one row in it (fixed decimals: the same run gives the same
  /// bytes).
  static std::string CsvHeader();
  static std::string CsvRow(const LogRow& row);

 private:
  scenarios::PartnerCommand UserCommand(const scenarios::PartnerSense& sense, double dt);
  void TrackUserPoint(const Eigen::Vector3d& goal, double dt);

  const robot::RobotModel& model_;
  SessionConfig config_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::PartnerHand> hand_;
  std::unique_ptr<scenarios::PartnerScript> script_;
  // the user's partner: following through a one-segment follow script of its own, started at
  // follow_t0_; leading toward the tracked point; the handover back to the script
  std::unique_ptr<scenarios::PartnerScript> user_follow_;
  PartnerDriver driver_ = PartnerDriver::kScript;
  bool user_lead_ = false, user_started_ = false;
  double follow_t0_ = 0;
  Eigen::Vector3d user_point_ = Eigen::Vector3d::Zero(), user_filtered_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d user_v_ = Eigen::Vector3d::Zero();  // the tracked point's velocity
  Eigen::Vector3d user_recentre_ = Eigen::Vector3d::Zero();
  double handover_t0_ = -1;  // < 0: none
  double handover_seconds_ = kUserBlend;
  scenarios::PartnerCommand handover_from_;
  double scenario_speed_ = 1.0, scenario_offset_ = 0.0;  // scenario time = t + offset
  scenarios::PartnerCommand script_command_;
  std::unique_ptr<control::Controller> controller_;
  Eigen::VectorXd q_rest_;
  int palm_link_, center_link_;
  robot::LinkFrames X_;
  Eigen::VectorXd q_, qd_;  // the joint state each step reads (kept: no allocation per step)
  scenarios::PartnerCommand command_;
  sim::ContactReading contact_;
  // the tremor
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  Eigen::Vector3d tremor_ = Eigen::Vector3d::Zero();
  // the window and the totals
  int window_steps_ = 0, window_contact_ = 0, window_shifts_ = 0;
  double window_force_ = 0;
  uint64_t contact_steps_ = 0;
  double force_sum_ = 0, force_sq_ = 0;
  LogRow row_;
  Summary summary_;
};

}  // namespace sticky::game
