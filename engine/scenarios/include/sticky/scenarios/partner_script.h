// The virtual partner's behaviour: every step, from what the person sees and feels, where the
// coupling spring pulls its hand (a sphere of radius r on a spring of stiffness k).
//
// lead    the intended contact point c(t) goes round the segment's path; the hand target is
//         p_T = c + n (r - push / k) + recenter_gain * (palm - hand, tangential to the palm)
//         + that tangential offset's integral over kRecentreSeconds (at most kRecentreMax), so
//         the sphere presses with about `push` N when the palm is at c and keeps to the palm's
//         middle; v_T = dc/dt.
// follow  p_T = palm + side + n (r - push' / k): pushing lightly along the normal, yielding
//         sideways (side: the hand's own offset from the palm's centre, at most kBeside, v_T
//         sideways its own velocity; a hand farther off is brought to the palm); push' = push +
//         stance_stiffness * (how far the palm has come toward the partner, along n, from the
//         palm's mean over the last kStanceSeconds of leading, low-passed over kNearerSeconds
//         so that a drift is answered, not the loop's own motion), never below 0 and bounded by
//         a few times push. What it feels of the palm (place, normal, velocity) is
//         Scenario::delay seconds old; its own hand, now.
// away    p_T = palm0 + n0 (r + away_distance), v_T = 0 (palm0, n0: at the segment's start).
// shove   p_T = palm0 - n0 (shove_distance - r) for shove_seconds (about k shove_distance N),
//         then following, the release smoothed over kRelease.
//
// A lead segment after another mode starts its path at the point nearest the palm (a phase
// shift kept by the lead segments after it), as a person taking the lead starts from where the
// hands are.
//
// The phase (laps) is one closed-form function of time, the integral of a rate that each lead
// segment ramps (smoothstep, over its blend) from the rate before to direction * speed /
// period: a speed, period or direction change moves the path point without a jump, at a
// continuous speed. Other modes keep the last lead rate, so the partner's rhythm goes on while
// it follows and a later lead segment picks it up. A switch to segment j blends with smoothstep
// over its `blend` seconds from segment j-1's command, still evaluated live (itself blending if its
// own blend had not ended), to j's; position and velocity stay continuous. Shove segments switch at
// once. The first segment blends from holding the hand where it was at the first step.
#pragma once

#include <cstddef>
#include <deque>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sticky/scenarios/scenario.h"

namespace sticky::scenarios {

/// What the person sees and feels (the true state, as a person would).
struct PartnerSense {
  double t = 0;                                         ///< s since the start
  Eigen::Vector3d palm_W = Eigen::Vector3d::Zero();     ///< the palm centre, on its surface
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  ///< the palm's outward normal
  Eigen::Vector3d palm_v_W = Eigen::Vector3d::Zero();   ///< the palm centre's velocity
  Eigen::Vector3d hand_W = Eigen::Vector3d::Zero();     ///< the partner's sphere centre
  Eigen::Vector3d hand_v_W = Eigen::Vector3d::Zero();
  bool in_contact = false;
};

struct PartnerCommand {
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();  ///< where the spring pulls the sphere centre
  Eigen::Vector3d v_WT = Eigen::Vector3d::Zero();  ///< that point's velocity
  PartnerMode mode = PartnerMode::kLead;
  int segment = 0;
  /// lead: the contact point the partner intends (for logs and drawing); otherwise the palm.
  Eigen::Vector3d path_point = Eigen::Vector3d::Zero();
};

class PartnerScript {
 public:
  /// Loads the recordings (csv_override stands in for an empty csv field; ScenarioPlayed() shows
  /// the file used) and plans the phase. Throws ScenarioError "scenario:line: ..." for a recording
  /// that is missing, malformed (the CSV's own file:line follows), too short or out of reach, and
  /// core::ArgumentError for a radius or stiffness that is not positive and finite.
  PartnerScript(const Scenario& s, double hand_radius, double stiffness,
                const std::string& csv_override = "");

  /// The command for the step at sense.t; deterministic, no randomness. A sense with a
  /// non-finite value or a zero normal returns the last command again; a non-finite sense.t
  /// is replaced by the last time plus dt. Time is expected to go forward: the palm at each
  /// segment's start is taken at the first step that reaches it.
  PartnerCommand Step(const PartnerSense& sense, double dt);

  /// The contact-point path of lead segment `segment` at time t (drift applied), for tests
  /// and drawing; core::ArgumentError for another segment.
  Eigen::Vector3d PathPoint(int segment, double t) const;
  /// The partner's phase at time t, in laps.
  double Phase(double t) const;

  const Scenario& ScenarioPlayed() const { return scenario_; }
  /// The push (N) every segment uses from now on instead of its own (>= 0, finite; the
  /// window's Partner panel), or < 0: the scenario's again. core::ArgumentError for NaN or
  /// more than kMaxPush.
  void SetPushOverride(double push_n);
  double PushOverride() const { return push_override_; }
  /// The push of segment k now: the override, or the segment's own.
  double Push(int k) const { return push_override_ >= 0 ? push_override_ : scenario_.PushOf(k); }
  static constexpr double kMaxPush = 30.0;
  /// Leading, the recentring's integral: its time constant (s) and its largest offset (m).
  static constexpr double kRecentreSeconds = 2.0, kRecentreMax = 0.05;
  /// One step of a leading hand's recentring integral *r: with `integrate`, the hand's
  /// sideways offset from the palm's middle (sideways to the unit normal n) accumulated over
  /// kRecentreSeconds; then *r kept sideways to n and at most kRecentreMax long. The script's
  /// own lead and a user's (game::Session::UserLead) share it.
  static void Recentre(const PartnerSense& s, const Eigen::Vector3d& n, double step, bool integrate,
                       Eigen::Vector3d* r);
  /// Where the palm has been, on average, while the partner led (a running mean).
  const Eigen::Vector3d& Stance() const { return stance_; }

 private:
  double push_override_ = -1.0;
  Eigen::Vector3d stance_ = Eigen::Vector3d::Zero();
  bool have_stance_ = false;
  double nearer_ = 0.0;  // following: the palm's approach along the normal, low-passed
  Eigen::Vector3d recentre_ = Eigen::Vector3d::Zero();  // leading: the recentring's integral
  struct Recording {
    std::vector<double> t;  // from 0
    std::vector<Eigen::Vector3d> p;
    Eigen::Vector3d mean;
    double join = 0.5;  // s of the end bent toward the start when looping
  };
  struct Plan {
    double rate0 = 0;   // laps per second at the segment's start
    double rate = 0;    // laps per second once its blend is over
    double phase0 = 0;  // laps at the segment's start
    int recording = -1;
    bool started = false;
    double shift = 0;  // laps added to the phase on this segment's path
    Eigen::Vector3d palm0 = Eigen::Vector3d::Zero(), n0 = Eigen::Vector3d::UnitZ();
  };
  struct Target {
    Eigen::Vector3d p, v, path_point;
  };

  // the rate and the phase `tau` seconds into segment k
  double RateIn(size_t k, double tau) const;
  double PhaseIn(size_t k, double tau) const;
  // segment k's path at time t (its centre) and phase u
  Eigen::Vector3d PathAt(int segment, double t, double u) const;
  // at segment k's first step: its phase shift (see Step)
  void StartPath(int k, double t, const Eigen::Vector3d& palm, const Eigen::Vector3d& palm_v);
  Eigen::Vector3d RecordingAt(const Recording& rec, const PathSpec& path, double phase) const;
  Target Raw(int k, const PartnerSense& s, const Eigen::Vector3d& n, double t) const;
  Target Follow(int k, const PartnerSense& s) const;
  Target Blended(int k, const PartnerSense& s, const Eigen::Vector3d& n, double t) const;

  Scenario scenario_;
  double radius_, stiffness_;
  std::vector<Recording> recordings_;
  std::vector<Plan> plan_;
  Eigen::Vector3d hand0_ = Eigen::Vector3d::Zero();
  bool have_hand0_ = false;
  double last_t_ = 0;
  PartnerCommand last_;
  // following: what the partner feels of the palm, Scenario::delay late (felt_), from the
  // senses of the last delay seconds (oldest first)
  std::deque<PartnerSense> felt_history_;
  PartnerSense felt_;
};

}  // namespace sticky::scenarios
