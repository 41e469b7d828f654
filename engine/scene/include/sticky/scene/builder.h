// SceneBuilder: the game's state (the robot's link frames, the partner's hand, the contact,
// the controller's knots and gaze, the learner's memory and its path ahead) as a SceneFrame
// of plain draw data (scene.h). No GL. The app fills one frame per picture (60 Hz), so a
// frame is refilled in place: once its vectors have grown, filling allocates nothing.
//
// Order of a frame's solids (the tests and the renderer's tint rely on it): the robot's
// shapes first, in Shapes() order; then the partner (hand, torso, head, upper arm, forearm),
// the contact (marker, arrow shaft, arrow head), the knots and the suggested point. Lines:
// the knots' polyline, the gaze rays (left eye, right eye), the predicted path, the workspace
// cube, the floor grid, each when shown. The cloud's points follow the memory's heap array
// (PrototypeMemory::HeapArray()), one per live prototype.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sticky/game/session.h"
#include "sticky/learning/learner.h"
#include "sticky/robot/kinematics.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scene/scene.h"

namespace sticky::scene {

/// The colours of a frame's items.
struct Palette {
  /// Multiplies the URDF's own colours (LinkShape::colour): its grey body comes out a light
  /// grey-blue.
  Colour robot_tint{0.92f, 0.96f, 1.10f, 1.0f};
  Colour partner{0.87f, 0.68f, 0.55f, 1.0f};  ///< skin, the arm and the head
  /// the hand, see-through: the contact marker and the force arrow are inside it
  Colour partner_hand{0.87f, 0.68f, 0.55f, 0.55f};
  Colour partner_body{0.45f, 0.52f, 0.60f, 1.0f};  ///< the torso (clothed)
  Colour contact{0.90f, 0.15f, 0.12f, 1.0f};       ///< the marker and the force arrow
  Colour knots{0.85f, 0.20f, 0.80f, 1.0f};
  Colour suggested{1.00f, 0.55f, 0.10f, 1.0f};
  Colour predicted{0.20f, 0.80f, 0.35f, 1.0f};
  Colour gaze{0.98f, 0.88f, 0.35f, 0.85f};
  Colour workspace{0.55f, 0.60f, 0.75f, 0.35f};
  Colour grid{0.80f, 0.80f, 0.80f, 0.60f};
};

/// Sizes of the markers and of the partner's drawn body (m).
struct Marks {
  double knot_radius = 0.007;
  double suggested_radius = 0.012;
  double contact_radius = 0.006;
  double arrow_radius = 0.004;              ///< the force arrow's shaft
  double arrow_head_length = 0.03;          ///< at most, and at most a third of the arrow
  double upper_arm = 0.30, forearm = 0.28;  ///< the partner's arm segments
  double upper_arm_radius = 0.045, forearm_radius = 0.038;
  double head_radius = 0.09;
  double grid_spacing = 0.1;
  double grid_half_x = 0.6, grid_min_z = -0.4, grid_max_z = 1.2;  ///< the floor's extent
};

/// One of the robot's shapes, ready to pose: Solid::X_WS = X_WL[link] * X_LS.
struct LinkShape {
  int link = 0;
  Primitive shape = Primitive::kBox;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Colour colour{0.7f, 0.7f, 0.7f, 1.0f};  ///< the URDF's (Palette::robot_tint applies on top)
};

/// The partner's arm as drawn: shoulder, elbow and hand (W). The elbow bends down and
/// outward (toward the shoulder's side of the face); a hand out of reach gets a straight arm
/// pointing at it.
struct ArmPose {
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero(), elbow = Eigen::Vector3d::Zero(),
                  hand = Eigen::Vector3d::Zero();
  bool reached = true;  ///< false: the hand is farther than the two segments
};
ArmPose PartnerArm(const Eigen::Vector3d& shoulder_W, const Eigen::Vector3d& hand_W,
                   const Eigen::Vector3d& outward_W, double upper, double fore);

class SceneBuilder {
 public:
  /// Precomputes every link's shapes (its visuals, or
  /// its colliders when it has no visuals) and the eyes and the floor's height.
  explicit SceneBuilder(const robot::RobotModel& model);

  /// The frame of the session as it is now; *f is refilled in place (its old content gone,
  /// its storage kept).
  void Fill(const game::Session& s, const SceneOptions& o, SceneFrame* f);
  /// A memory with no game (a learner loaded from a file): the prototype cloud, the workspace
  /// cube and the floor grid, as the options say; nothing else.
  void FillMemory(const learning::Learner& l, const SceneOptions& o, SceneFrame* f);
  /// The same with every switch on: the cloud, the cube and the floor.
  void FillMemory(const learning::Learner& l, SceneFrame* f) { FillMemory(l, SceneOptions{}, f); }

  const std::vector<LinkShape>& Shapes() const { return shapes_; }
  /// The floor grid's height (W y): the lowest point of the root link's shapes.
  double FloorY() const { return floor_y_; }
  Palette& Colours() { return palette_; }
  const Palette& Colours() const { return palette_; }
  Marks& Sizes() { return marks_; }
  const Marks& Sizes() const { return marks_; }

 private:
  // a line of the frame to (re)fill: the next of the old ones, or a new one
  Polyline& NextLine(SceneFrame* f);
  void Begin(SceneFrame* f);
  void End(SceneFrame* f);
  void AddRobot(SceneFrame* f) const;
  void AddPartner(const game::Session& s, const Eigen::Vector3d& hand_W, SceneFrame* f) const;
  void AddGaze(const Eigen::Vector3d& gaze_W, SceneFrame* f);
  void AddContact(const sim::ContactReading& c, double force_scale, SceneFrame* f) const;
  void AddKnots(const control::Controller& c, SceneFrame* f);
  void AddPredicted(const learning::Learner& l, int steps, SceneFrame* f);
  void AddCloud(const learning::Learner& l, SceneFrame* f) const;
  void AddWorkspace(const learning::LearnerParams& p, SceneFrame* f);
  void AddGrid(SceneFrame* f);

  std::vector<LinkShape> shapes_;
  std::vector<int> eyes_;  // the eye links found in the model
  double floor_y_ = 0.0;
  Palette palette_;
  Marks marks_;
  // per frame, kept: the lines refilled so far, the link frames, the rollout
  size_t lines_used_ = 0;
  robot::LinkFrames X_WL_;
  std::vector<learning::Prediction> rollout_;
};

}  // namespace sticky::scene
