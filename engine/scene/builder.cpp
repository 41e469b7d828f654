#include "sticky/scene/builder.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sticky::scene {
namespace {

// the eye links of the humanoid (assets/robots/humanoid.urdf); a model without them has no rays
constexpr const char* kEyeLinks[] = {"l_eye", "r_eye"};

Colour Tinted(const Colour& rgba, const Colour& tint) {
  Colour c = rgba.cwiseProduct(tint);
  for (int k = 0; k < 4; ++k) c[k] = std::clamp(c[k], 0.0f, 1.0f);
  return c;
}

LinkShape FromUrdf(int link, const robot::Shape& g) {
  LinkShape s;
  s.link = link;
  s.X_LS = g.X_LG;
  s.colour = g.rgba.cast<float>();
  switch (g.type) {
    case robot::Shape::Type::kBox:
      s.shape = Primitive::kBox;
      s.scale = g.size;
      break;
    case robot::Shape::Type::kSphere:
      s.shape = Primitive::kSphere;
      s.scale.setConstant(2.0 * g.radius);
      break;
    case robot::Shape::Type::kCylinder:
      // both along z of their frame: the URDF's cylinder is the unit cylinder scaled
      s.shape = Primitive::kCylinder;
      s.scale = Eigen::Vector3d(2.0 * g.radius, 2.0 * g.radius, g.length);
      break;
  }
  return s;
}

// the lowest W y of a shape posed at X_WS (half-extents along y of each axis)
double LowestY(const LinkShape& s, const Eigen::Isometry3d& X_WL) {
  const Eigen::Isometry3d X_WS = X_WL * s.X_LS;
  const Eigen::Matrix3d& R = X_WS.linear();
  double half = 0.0;
  switch (s.shape) {
    case Primitive::kBox:
      for (int i = 0; i < 3; ++i) half += 0.5 * std::abs(R(1, i)) * s.scale[i];
      break;
    case Primitive::kSphere:
      half = 0.5 * s.scale.x();
      break;
    case Primitive::kCylinder:
    case Primitive::kCone: {
      const double c = std::abs(R(1, 2));
      half = 0.5 * c * s.scale.z() + 0.5 * s.scale.x() * std::sqrt(std::max(0.0, 1.0 - c * c));
      break;
    }
  }
  return X_WS.translation().y() - half;
}

Solid Sphere(const Eigen::Vector3d& p_W, double radius, const Colour& colour) {
  Solid s;
  s.shape = Primitive::kSphere;
  s.X_WS = Eigen::Isometry3d::Identity();
  s.X_WS.translation() = p_W;
  s.scale.setConstant(2.0 * radius);
  s.colour = colour;
  return s;
}

// a cylinder or cone from a to b (a cone's base at a, its tip at b); nothing when a = b
bool Along(Primitive shape, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
           const Colour& colour, Solid* out) {
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  if (!(len > 1e-9)) return false;
  out->shape = shape;
  out->X_WS = Eigen::Isometry3d::Identity();
  out->X_WS.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / len).toRotationMatrix();
  out->X_WS.translation() = 0.5 * (a + b);
  out->scale = Eigen::Vector3d(2.0 * radius, 2.0 * radius, len);
  out->colour = colour;
  return true;
}

void AddAlong(Primitive shape, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
              const Colour& colour, SceneFrame* f) {
  Solid s;
  if (Along(shape, a, b, radius, colour, &s)) f->solids.push_back(s);
}

}  // namespace

ArmPose PartnerArm(const Eigen::Vector3d& shoulder_W, const Eigen::Vector3d& hand_W,
                   const Eigen::Vector3d& outward_W, double upper, double fore) {
  ArmPose a;
  a.shoulder = shoulder_W;
  a.hand = hand_W;
  const Eigen::Vector3d d = hand_W - shoulder_W;
  const double len = d.norm();
  // a hand on the shoulder has no direction: hang the arm down
  const Eigen::Vector3d u = len > 1e-9 ? Eigen::Vector3d(d / len) : -Eigen::Vector3d::UnitY();
  if (len >= upper + fore) {
    a.reached = false;
    a.elbow = shoulder_W + upper * u;
    return a;
  }
  // the triangle shoulder-elbow-hand: the elbow lies a along u and h off it, in the plane of
  // u and the preferred bend (down and outward), so the drawn arm bends like a person's
  const double r = std::max(len, std::abs(upper - fore) + 1e-6);
  const double along = (upper * upper - fore * fore + r * r) / (2.0 * r);
  const double off = std::sqrt(std::max(0.0, upper * upper - along * along));
  Eigen::Vector3d bend = -Eigen::Vector3d::UnitY() + 0.5 * outward_W;
  bend -= bend.dot(u) * u;
  if (bend.norm() < 1e-6) bend = u.unitOrthogonal();
  a.elbow = shoulder_W + along * u + off * bend.normalized();
  return a;
}

SceneBuilder::SceneBuilder(const robot::RobotModel& model) {
  for (int i = 0; i < model.NumLinks(); ++i) {
    const robot::Link& link = model.LinkAt(i);
    const auto& shapes = link.visuals.empty() ? link.collisions : link.visuals;
    for (const robot::Shape& g : shapes) shapes_.push_back(FromUrdf(i, g));
  }
  for (const char* name : kEyeLinks)
    if (const int i = model.FindLink(name); i >= 0) eyes_.push_back(i);
  // the floor under the robot: the bottom of its root (the pelvis), which the world fixes at
  // the identity, so it does not move with the posture
  floor_y_ = std::numeric_limits<double>::infinity();
  for (const LinkShape& s : shapes_)
    if (s.link == 0) floor_y_ = std::min(floor_y_, LowestY(s, Eigen::Isometry3d::Identity()));
  if (!std::isfinite(floor_y_)) floor_y_ = 0.0;
  X_WL_.reserve(static_cast<size_t>(model.NumLinks()));
}

Polyline& SceneBuilder::NextLine(SceneFrame* f) {
  if (lines_used_ == f->lines.size()) f->lines.emplace_back();
  Polyline& l = f->lines[lines_used_++];
  // a reused line keeps its points' storage
  l.points.clear();
  l.colour = Colour(1.0f, 1.0f, 1.0f, 1.0f);
  l.width_px = 1.5f;
  l.segments = false;
  l.on_top = false;
  return l;
}

void SceneBuilder::Begin(SceneFrame* f) {
  f->t = 0.0;
  f->solids.clear();
  f->prototypes.points.clear();
  f->frozen = false;
  f->banner.clear();
  f->hand_W.setZero();
  f->partner_W.setZero();
  f->has_partner = false;
  f->contact = false;
  f->contact_W.setZero();
  f->force_n = 0.0;
  lines_used_ = 0;
}

void SceneBuilder::End(SceneFrame* f) {
  // lines beyond this frame's go (a frame with as many lines as the last frees nothing)
  f->lines.resize(lines_used_);
}

void SceneBuilder::Fill(const game::Session& s, const SceneOptions& o, SceneFrame* f) {
  Begin(f);
  const control::Controller& c = s.Controller();
  const control::ControlStatus& st = c.Status();
  // Session has no const Hand(); reading where the sphere is changes nothing
  const sim::PartnerHand& hand = s.Hand();
  const Eigen::Vector3d partner_W = hand.Position();

  f->t = s.Time();
  f->hand_W = st.hand;
  f->partner_W = partner_W;
  f->has_partner = true;
  f->contact = s.Contact().in_contact;
  f->contact_W = s.Contact().point_W;
  f->force_n = s.Contact().normal_force;
  if (st.mode == control::Mode::kFrozen) {
    f->frozen = true;
    f->banner = "FROZEN: " + st.freeze.Describe();
  }

  if (o.robot) {
    s.World().Frames(&X_WL_);
    AddRobot(f);
  }
  if (o.partner) AddPartner(s, partner_W, f);
  if (o.force && f->contact) AddContact(s.Contact(), o.force_scale, f);
  if (o.knots) AddKnots(c, f);
  if (o.gaze) {
    if (!o.robot) s.World().Frames(&X_WL_);
    AddGaze(st.gaze_point, f);
  }
  const learning::Learner& l = c.Learner();
  if (o.predicted) AddPredicted(l, o.predicted_steps, f);
  if (o.prototypes) AddCloud(l, f);
  if (o.workspace) AddWorkspace(l.Params(), f);
  if (o.grid) AddGrid(f);
  End(f);
}

void SceneBuilder::FillMemory(const learning::Learner& l, const SceneOptions& o, SceneFrame* f) {
  Begin(f);
  if (o.prototypes) AddCloud(l, f);
  if (o.workspace) AddWorkspace(l.Params(), f);
  if (o.grid) AddGrid(f);
  End(f);
}

void SceneBuilder::AddRobot(SceneFrame* f) const {
  for (const LinkShape& ls : shapes_) {
    Solid s;
    s.shape = ls.shape;
    s.X_WS = X_WL_[static_cast<size_t>(ls.link)] * ls.X_LS;
    s.scale = ls.scale;
    s.colour = Tinted(ls.colour, palette_.robot_tint);
    f->solids.push_back(s);
  }
}

void SceneBuilder::AddPartner(const game::Session& s, const Eigen::Vector3d& hand_W,
                              SceneFrame* f) const {
  const scenarios::Stance& stance = s.Config().scenario.stance;
  const double radius = s.Hand().Params().radius;
  f->solids.push_back(Sphere(hand_W, radius, palette_.partner_hand));

  // the body stands behind its face and shoulders, away from the robot along W's z (forward,
  // toward the partner: the partner faces the robot whichever way the palm is turned); the
  // shoulders' midline passes through the face
  const Eigen::Vector3d forward = Eigen::Vector3d::UnitZ();
  const double half_width = std::max(0.12, std::abs(stance.shoulder.x() - stance.face.x()));
  const double torso_height = 0.5, torso_depth = 0.2;
  Solid torso;
  torso.shape = Primitive::kBox;
  torso.X_WS = Eigen::Isometry3d::Identity();
  torso.X_WS.translation() =
      Eigen::Vector3d(stance.face.x(), stance.shoulder.y(), stance.shoulder.z()) +
      Eigen::Vector3d(0.0, -0.5 * torso_height + 0.03, 0.0) + (0.5 * torso_depth - 0.04) * forward;
  torso.scale = Eigen::Vector3d(2.0 * half_width, torso_height, torso_depth);
  torso.colour = palette_.partner_body;
  f->solids.push_back(torso);
  f->solids.push_back(Sphere(stance.face + marks_.head_radius * 0.85 * forward, marks_.head_radius,
                             palette_.partner));

  const Eigen::Vector3d outward =
      Eigen::Vector3d(stance.shoulder.x() >= stance.face.x() ? 1.0 : -1.0, 0.0, 0.0);
  const ArmPose arm =
      PartnerArm(stance.shoulder, hand_W, outward, marks_.upper_arm, marks_.forearm);
  AddAlong(Primitive::kCylinder, arm.shoulder, arm.elbow, marks_.upper_arm_radius, palette_.partner,
           f);
  // out of reach the forearm still ends at the hand: the drawing stretches, the pose is true
  AddAlong(Primitive::kCylinder, arm.elbow, arm.hand, marks_.forearm_radius, palette_.partner, f);
}

void SceneBuilder::AddContact(const sim::ContactReading& c, double force_scale,
                              SceneFrame* f) const {
  f->solids.push_back(Sphere(c.point_W, marks_.contact_radius, palette_.contact));
  const double len = c.normal_force * force_scale;
  if (!(len > 1e-6) || c.normal_W.squaredNorm() < 0.5) return;
  // shaft plus head make the whole length: force * force_scale
  const Eigen::Vector3d n = c.normal_W.normalized();
  const double head = std::min(marks_.arrow_head_length, len / 3.0);
  const Eigen::Vector3d neck = c.point_W + (len - head) * n;
  AddAlong(Primitive::kCylinder, c.point_W, neck, marks_.arrow_radius, palette_.contact, f);
  AddAlong(Primitive::kCone, neck, c.point_W + len * n, 2.5 * marks_.arrow_radius, palette_.contact,
           f);
}

void SceneBuilder::AddKnots(const control::Controller& c, SceneFrame* f) {
  const std::vector<Eigen::Vector3d>& knots = c.Knots().Knots();
  for (const Eigen::Vector3d& p : knots)
    f->solids.push_back(Sphere(p, marks_.knot_radius, palette_.knots));
  if (knots.size() >= 2) {
    Polyline& line = NextLine(f);
    line.colour = palette_.knots;
    line.width_px = 1.5f;
    for (const Eigen::Vector3d& p : knots) line.points.push_back(p.cast<float>());
  }
  f->solids.push_back(Sphere(c.Status().suggested, marks_.suggested_radius, palette_.suggested));
}

void SceneBuilder::AddGaze(const Eigen::Vector3d& gaze_W, SceneFrame* f) {
  for (const int eye : eyes_) {
    Polyline& ray = NextLine(f);
    ray.colour = palette_.gaze;
    ray.width_px = 1.5f;
    ray.on_top = true;
    ray.points.push_back(X_WL_[static_cast<size_t>(eye)].translation().cast<float>());
    ray.points.push_back(gaze_W.cast<float>());
  }
}

void SceneBuilder::AddPredicted(const learning::Learner& l, int steps, SceneFrame* f) {
  l.Rollout(steps, &rollout_);
  if (rollout_.empty()) return;
  Polyline& path = NextLine(f);
  path.colour = palette_.predicted;
  path.width_px = 2.5f;
  for (const learning::Prediction& p : rollout_) path.points.push_back(p.p.cast<float>());
}

void SceneBuilder::AddCloud(const learning::Learner& l, SceneFrame* f) const {
  // the heap array holds exactly the live slots: no dead slots to skip, unlike SlotCount()
  const learning::PrototypeMemory& m = l.Memory();
  f->prototypes.points.reserve(m.Size());
  for (const uint32_t slot : m.HeapArray()) {
    const learning::StoredPrototype sp = m.Get(slot);
    CloudPoint c;
    c.p = sp.proto.p.cast<float>();
    c.v = sp.proto.v.cast<float>();
    c.rgba = PackRgba(BlendColour(sp.blends));
    f->prototypes.points.push_back(c);
  }
}

void SceneBuilder::AddWorkspace(const learning::LearnerParams& p, SceneFrame* f) {
  const Eigen::Vector3f c(static_cast<float>(p.center_x), static_cast<float>(p.center_y),
                          static_cast<float>(p.center_z));
  const float h = static_cast<float>(0.5 * p.grid * p.voxel);
  Polyline& cube = NextLine(f);
  cube.colour = palette_.workspace;
  cube.width_px = 1.0f;
  cube.segments = true;
  // the 12 edges: for each axis, the 4 edges along it (the other two coordinates at +-h)
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector3f from = c, to = c;
      from[a] = to[a] = c[a] + ((k & 1) ? h : -h);
      from[b] = to[b] = c[b] + ((k & 2) ? h : -h);
      from[axis] = c[axis] - h;
      to[axis] = c[axis] + h;
      cube.points.push_back(from);
      cube.points.push_back(to);
    }
  }
}

void SceneBuilder::AddGrid(SceneFrame* f) {
  Polyline& grid = NextLine(f);
  grid.colour = palette_.grid;
  grid.width_px = 1.0f;
  grid.segments = true;
  const float y = static_cast<float>(floor_y_);
  const double step = marks_.grid_spacing;
  const float x0 = static_cast<float>(-marks_.grid_half_x), x1 = -x0;
  const float z0 = static_cast<float>(marks_.grid_min_z),
              z1 = static_cast<float>(marks_.grid_max_z);
  // counted, not accumulated, so the lines fall on exact multiples of the spacing
  const int nx = static_cast<int>(std::lround(2.0 * marks_.grid_half_x / step));
  for (int i = 0; i <= nx; ++i) {
    const float x = static_cast<float>(-marks_.grid_half_x + i * step);
    grid.points.emplace_back(x, y, z0);
    grid.points.emplace_back(x, y, z1);
  }
  const int nz = static_cast<int>(std::lround((marks_.grid_max_z - marks_.grid_min_z) / step));
  for (int i = 0; i <= nz; ++i) {
    const float z = static_cast<float>(marks_.grid_min_z + i * step);
    grid.points.emplace_back(x0, y, z);
    grid.points.emplace_back(x1, y, z);
  }
}

}  // namespace sticky::scene
