// URDF -> RobotModel. urdfdom parses the file; a TinyXML pass over the same text first
// catches what urdfdom would report without a line number (or silently accept: a <limit>
// without lower/upper defaults both to 0), so most messages can say "file:line: problem".
#include "sticky/robot/robot_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>

#include "sticky/io/files.h"

namespace sticky::robot {
namespace {

[[noreturn]] void Fail(const std::string& source, int line, const std::string& what) {
  std::string where = source;
  if (line > 0) where += ":" + std::to_string(line);
  throw RobotModelError(where + ": " + what);
}

// urdfdom reports through console_bridge: collect its errors while it parses (the handler
// is process-wide: parse from one thread at a time)
class ErrorCapture : public console_bridge::OutputHandler {
 public:
  ErrorCapture() { console_bridge::useOutputHandler(this); }
  ~ErrorCapture() override { console_bridge::restorePreviousOutputHandler(); }
  ErrorCapture(const ErrorCapture&) = delete;
  ErrorCapture& operator=(const ErrorCapture&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  const std::string& Text() const { return text_; }

 private:
  std::string text_;
};

// where each <link> and <joint> is, and the joints in document order
struct XmlIndex {
  int robot_line = 0;
  std::map<std::string, int> link_line, joint_line;
  std::map<std::string, int> joint_order;
};

bool Finite(double v) {
  return std::isfinite(v);
}

// a double attribute; false when absent, Fail when present but not a finite number
bool ReadDouble(const TiXmlElement* e, const char* attr, double* out, const std::string& source,
                const std::string& owner) {
  const char* s = e->Attribute(attr);
  if (!s) return false;
  std::istringstream in(s);
  in.imbue(std::locale::classic());
  double v = 0.0;
  if (!(in >> v) || !(in >> std::ws).eof() || !Finite(v))
    Fail(source, e->Row(), owner + ": " + attr + "=\"" + s + "\" is not a finite number");
  *out = v;
  return true;
}

// the bounds of every number a URDF holds, by attribute: a robot a few metres across, of
// finite masses, inertias and limits (MalformedUrdf.NumbersThatMakeNoRobotAreRefused)
struct NumberBound {
  const char* element;
  const char* attr;  // nullptr: every attribute of the element
  double lo, hi;
  const char* unit;
};
constexpr NumberBound kBounds[] = {
    {"origin", "xyz", -10, 10, "m"},
    {"origin", "rpy", -100, 100, "rad"},
    {"axis", "xyz", -1e3, 1e3, ""},
    {"box", "size", 0, 10, "m"},
    {"sphere", "radius", 0, 10, "m"},
    {"cylinder", "radius", 0, 10, "m"},
    {"cylinder", "length", 0, 10, "m"},
    {"mass", "value", 0, 1e4, "kg"},
    {"inertia", nullptr, -1e4, 1e4, "kg m^2"},
    {"limit", "lower", -100, 100, "rad"},
    {"limit", "upper", -100, 100, "rad"},
    {"limit", "effort", 0, 1e6, "N m"},
    {"limit", "velocity", 0, 1e4, "rad/s"},
    {"dynamics", nullptr, 0, 1e6, ""},
};

void CheckNumbers(const TiXmlElement* root, const std::string& source) {
  // depth first without recursion (the nesting is capped, but a loop needs no stack at all)
  std::vector<const TiXmlElement*> todo{root};
  while (!todo.empty()) {
    const TiXmlElement* e = todo.back();
    todo.pop_back();
    for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
      todo.push_back(c);
    const std::string tag = e->Value();
    for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      for (const NumberBound& b : kBounds) {
        if (tag != b.element || (b.attr && std::string(a->Name()) != b.attr)) continue;
        std::istringstream in(a->Value());
        in.imbue(std::locale::classic());
        std::string word;
        while (in >> word) {
          std::istringstream w(word);
          w.imbue(std::locale::classic());
          double v = 0.0;
          // a word that is no number is left to the checks below and to urdfdom
          if (!(w >> v) || !(w >> std::ws).eof()) break;
          if (!Finite(v) || v < b.lo || v > b.hi) {
            std::ostringstream os;
            os << "<" << tag << " " << a->Name() << "=\"" << io::Excerpt(a->Value())
               << "\">: " << io::Excerpt(word, 24) << " is outside [" << b.lo << ", " << b.hi << "]"
               << (*b.unit ? " " : "") << b.unit;
            Fail(source, e->Row(), os.str());
          }
        }
      }
    }
  }
}

// the checks urdfdom cannot report with a line, on the raw XML
XmlIndex CheckXml(const std::string& xml, const std::string& source) {
  // TinyXML and urdfdom recurse into nested elements: too deep a file would overflow the stack
  // (MalformedUrdf.ElementsNestedTooDeepAreRefusedBeforeTinyXmlRecurses)
  try {
    io::CheckXmlNesting(xml, source);
  } catch (const io::InputError& e) {
    throw RobotModelError(e.what());
  }
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    std::string where = source;
    if (doc.ErrorRow() > 0)
      where += ":" + std::to_string(doc.ErrorRow()) + ":" + std::to_string(doc.ErrorCol());
    throw RobotModelError(where + ": malformed XML: " + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot")
    Fail(source, robot ? robot->Row() : 0,
         "the root element is <" + std::string(robot ? robot->Value() : "") + ">, not <robot>");

  XmlIndex index;
  index.robot_line = robot->Row();
  CheckNumbers(robot, source);
  int order = 0;
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Value();
    if (tag != "link" && tag != "joint") continue;
    const char* name = e->Attribute("name");
    if (!name || !*name) Fail(source, e->Row(), "<" + tag + "> without a name");
    auto& lines = tag == "link" ? index.link_line : index.joint_line;
    if (lines.count(name))
      Fail(source, e->Row(),
           tag + " '" + name + "' is defined twice (first on line " + std::to_string(lines[name]) +
               ")");
    lines[name] = e->Row();
    if (tag == "link") continue;

    // joints: only what this project supports, and complete limits
    const std::string owner = "joint '" + std::string(name) + "'";
    index.joint_order[name] = order++;
    const char* type_attr = e->Attribute("type");
    const std::string type = type_attr ? type_attr : "";
    if (type == "fixed") continue;
    if (type != "revolute")
      Fail(source, e->Row(),
           owner + ": type '" + type +
               "' is not supported (revolute or fixed: every moving joint needs limits)");
    const TiXmlElement* limit = e->FirstChildElement("limit");
    if (!limit)
      Fail(source, e->Row(),
           owner + " is revolute but has no <limit lower=\"..\" upper=\"..\" .../>");
    double lower = 0.0, upper = 0.0, v = 0.0;
    const bool has_lower = ReadDouble(limit, "lower", &lower, source, owner);
    const bool has_upper = ReadDouble(limit, "upper", &upper, source, owner);
    if (!has_lower || !has_upper)
      Fail(source, limit->Row(),
           owner + ": <limit> needs both lower and upper (urdfdom would take 0 for a missing one)");
    if (!(lower < upper))
      Fail(source, limit->Row(),
           owner + ": limit lower " + std::to_string(lower) + " is not below upper " +
               std::to_string(upper));
    if (!ReadDouble(limit, "effort", &v, source, owner))
      Fail(source, limit->Row(), owner + ": <limit> has no effort");
    if (!ReadDouble(limit, "velocity", &v, source, owner))
      Fail(source, limit->Row(), owner + ": <limit> has no velocity");
    if (const TiXmlElement* axis = e->FirstChildElement("axis")) {
      const char* xyz = axis->Attribute("xyz");
      std::istringstream in(xyz ? xyz : "");
      in.imbue(std::locale::classic());
      double a[3] = {0, 0, 0};
      if (!(in >> a[0] >> a[1] >> a[2]) || !Finite(a[0]) || !Finite(a[1]) || !Finite(a[2]) ||
          std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) < 1e-9)
        Fail(source, axis->Row(), owner + ": <axis xyz> must be three numbers, not all zero");
    }
  }
  return index;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

Shape ToShape(const urdf::Geometry& g, const urdf::Pose& origin, const std::string& source,
              int line, const std::string& owner) {
  Shape s;
  s.X_LG = ToIsometry(origin);
  switch (g.type) {
    case urdf::Geometry::SPHERE:
      s.type = Shape::Type::kSphere;
      s.radius = static_cast<const urdf::Sphere&>(g).radius;
      break;
    case urdf::Geometry::BOX: {
      const auto& d = static_cast<const urdf::Box&>(g).dim;
      s.type = Shape::Type::kBox;
      s.size = Eigen::Vector3d(d.x, d.y, d.z);
      break;
    }
    case urdf::Geometry::CYLINDER:
      s.type = Shape::Type::kCylinder;
      s.radius = static_cast<const urdf::Cylinder&>(g).radius;
      s.length = static_cast<const urdf::Cylinder&>(g).length;
      break;
    default:
      Fail(source, line, owner + ": only box, sphere and cylinder geometry is supported");
  }
  if (s.radius < 0.0 || s.length < 0.0 || (s.size.array() < 0.0).any() ||
      (s.type == Shape::Type::kBox ? (s.size.array() <= 0.0).any() : s.radius <= 0.0))
    Fail(source, line, owner + ": a shape needs positive dimensions");
  return s;
}

}  // namespace

RobotModel RobotModel::Load(const std::string& path) {
  std::string text;
  try {
    text = io::ReadInputFile(path, io::kMaxUrdfBytes, "robot model (URDF)");
  } catch (const io::InputError& e) {
    throw RobotModelError(e.what());
  }
  return Parse(text, path);
}

RobotModel RobotModel::Parse(const std::string& xml, const std::string& source) {
  const XmlIndex index = CheckXml(xml, source);

  urdf::ModelInterfaceSharedPtr urdf;
  {
    ErrorCapture capture;
    try {
      urdf = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      Fail(source, 0, std::string("urdfdom: ") + e.what());
    }
    if (!urdf)
      Fail(source, 0,
           "urdfdom: " + (capture.Text().empty() ? std::string("cannot parse") : capture.Text()));
  }
  auto link_line = [&](const std::string& n) {
    auto it = index.link_line.find(n);
    return it == index.link_line.end() ? 0 : it->second;
  };

  RobotModel model;
  model.name_ = urdf->getName();
  model.source_ = source;
  model.robot_line_ = index.robot_line;

  // depth first from the root, children in document order (urdfdom sorts them by name)
  struct Item {
    urdf::LinkConstSharedPtr link;
    int parent;
  };
  std::vector<Item> stack{{urdf->getRoot(), -1}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const urdf::Link& ul = *item.link;
    Link l;
    l.name = ul.name;
    l.parent = item.parent;
    l.line = link_line(ul.name);
    const std::string owner = "link '" + l.name + "'";

    if (item.parent >= 0) {
      const urdf::Joint& uj = *ul.parent_joint;
      l.joint = uj.name;
      l.X_PJ = ToIsometry(uj.parent_to_joint_origin_transform);
      if (uj.type == urdf::Joint::REVOLUTE) {
        l.joint_type = JointType::kRevolute;
        l.axis = Eigen::Vector3d(uj.axis.x, uj.axis.y, uj.axis.z).normalized();
        l.lower = uj.limits->lower;
        l.upper = uj.limits->upper;
        l.effort = uj.limits->effort;
        l.velocity = uj.limits->velocity;
        l.dof = static_cast<int>(model.dof_links_.size());
        model.dof_links_.push_back(static_cast<int>(model.links_.size()));
      }
    }

    if (ul.inertial) {
      const urdf::Inertial& in = *ul.inertial;
      const Eigen::Isometry3d X_LI = ToIsometry(in.origin);
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!Finite(in.mass) || in.mass < 0.0 || !I.allFinite())
        Fail(source, l.line, owner + ": mass and inertia must be finite, mass not negative");
      const Eigen::Vector3d principal =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
      const double tol = 1e-12 + 1e-9 * principal.cwiseAbs().maxCoeff();
      if (principal.minCoeff() < -tol || principal(0) + principal(1) < principal(2) - tol)
        Fail(source, l.line,
             owner +
                 ": the inertia is not physical (negative, or one principal moment "
                 "above the sum of the other two)");
      l.mass = in.mass;
      l.p_LCm = X_LI.translation();
      l.I_Cm = X_LI.linear() * I * X_LI.linear().transpose();
    }
    if (l.joint_type == JointType::kRevolute && !(l.mass > 0.0))
      Fail(source, l.line,
           owner + " moves (joint '" + l.joint + "') but has no mass: give it an <inertial> " +
               "with a positive mass");

    for (const auto& c : ul.collision_array)
      if (c && c->geometry)
        l.collisions.push_back(ToShape(*c->geometry, c->origin, source, l.line, owner));
    for (const auto& v : ul.visual_array) {
      if (!v || !v->geometry) continue;
      Shape s = ToShape(*v->geometry, v->origin, source, l.line, owner);
      if (v->material) {
        const auto& c = v->material->color;
        s.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
      }
      l.visuals.push_back(s);
    }

    const int self = static_cast<int>(model.links_.size());
    model.links_.push_back(std::move(l));

    // push children so that the first in the document is visited first
    std::vector<urdf::LinkSharedPtr> children = ul.child_links;
    auto order = [&](const urdf::LinkSharedPtr& c) {
      auto it = index.joint_order.find(c->parent_joint->name);
      return it == index.joint_order.end() ? 0 : it->second;
    };
    std::sort(children.begin(), children.end(),
              [&](const auto& a, const auto& b) { return order(a) > order(b); });
    for (const auto& c : children) stack.push_back({c, self});
  }
  return model;
}

int RobotModel::FindLink(std::string_view name) const {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

int RobotModel::FindDof(std::string_view joint_name) const {
  for (size_t k = 0; k < dof_links_.size(); ++k)
    if (links_[static_cast<size_t>(dof_links_[k])].joint == joint_name) return static_cast<int>(k);
  return -1;
}

int RobotModel::LinkIndex(std::string_view name) const {
  const int i = FindLink(name);
  if (i < 0)
    throw RobotModelError(source_ + ":" + std::to_string(robot_line_) +
                          ": the <robot> has no link '" + std::string(name) +
                          "', which the game needs");
  return i;
}

int RobotModel::DofIndex(std::string_view joint_name) const {
  const int k = FindDof(joint_name);
  if (k < 0)
    throw RobotModelError(source_ + ":" + std::to_string(robot_line_) +
                          ": the <robot> has no revolute joint '" + std::string(joint_name) +
                          "', which the game needs");
  return k;
}

std::vector<int> RobotModel::ChainDofs(int link) const {
  std::vector<int> dofs;
  for (int i = link; i >= 0; i = LinkAt(i).parent)
    if (LinkAt(i).dof >= 0) dofs.push_back(LinkAt(i).dof);
  std::reverse(dofs.begin(), dofs.end());
  return dofs;
}

bool RobotModel::DofMovesLink(int k, int link) const {
  const int j = DofLinkIndex(k);
  for (int i = link; i >= 0; i = LinkAt(i).parent)
    if (i == j) return true;
  return false;
}

Eigen::VectorXd RobotModel::LowerLimits() const {
  Eigen::VectorXd v(NumDofs());
  for (int k = 0; k < NumDofs(); ++k) v(k) = DofLink(k).lower;
  return v;
}

Eigen::VectorXd RobotModel::UpperLimits() const {
  Eigen::VectorXd v(NumDofs());
  for (int k = 0; k < NumDofs(); ++k) v(k) = DofLink(k).upper;
  return v;
}

Eigen::VectorXd RobotModel::MidRange() const {
  return 0.5 * (LowerLimits() + UpperLimits());
}

double RobotModel::TotalMass() const {
  double m = 0.0;
  for (const auto& l : links_) m += l.mass;
  return m;
}

void PrincipalInertia(const Link& l, double floor, Eigen::Matrix3d* R, Eigen::Vector3d* I) {
  const Eigen::Matrix3d& M = l.I_Cm;
  const double off = std::abs(M(0, 1)) + std::abs(M(0, 2)) + std::abs(M(1, 2));
  if (off <= 1e-15 * (1.0 + M.diagonal().cwiseAbs().maxCoeff())) {
    // already principal: keep the link's axes, exactly
    R->setIdentity();
    *I = M.diagonal();
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
    *R = eig.eigenvectors();
    if (R->determinant() < 0.0) R->col(2) = -R->col(2);
    *I = eig.eigenvalues();
  }
  if (l.joint_type == JointType::kRevolute) *I = I->cwiseMax(floor);
}

}  // namespace sticky::robot
