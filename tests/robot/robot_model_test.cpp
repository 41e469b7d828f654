// The URDF robot model: the humanoid's joints, limits and masses, and clear messages for
// malformed files.
#include "sticky/robot/robot_model.h"
#include "test_support.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace sticky::robot {
namespace {

const std::string kHumanoid = sticky::testing::HumanoidUrdf();

TEST(HumanoidModel, ThirteenJointsInOrder) {
  const RobotModel m = RobotModel::Load(kHumanoid);
  EXPECT_EQ(m.Name(), "sticky_humanoid");
  EXPECT_EQ(m.LinkAt(0).name, "pelvis");
  // torso and right arm are fixed: neck 2 + eyes 4 + left arm 7
  const std::vector<std::string> expected = {
      "neck_pan",    "neck_tilt",       "l_eye_pan",      "l_eye_tilt",    "r_eye_pan",
      "r_eye_tilt",  "l_shoulder_flex", "l_shoulder_abd", "l_humeral_rot", "l_elbow",
      "l_wrist_rot", "l_wrist_flex",    "l_wrist_dev"};
  ASSERT_EQ(m.NumDofs(), 13);
  for (int k = 0; k < m.NumDofs(); ++k) {
    EXPECT_EQ(m.DofLink(k).joint, expected[static_cast<size_t>(k)]) << k;
    EXPECT_EQ(m.DofIndex(expected[static_cast<size_t>(k)]), k);
  }
  EXPECT_EQ(m.NumLinks(), 19);
  // parents before children
  for (int i = 1; i < m.NumLinks(); ++i) EXPECT_LT(m.LinkAt(i).parent, i);
  EXPECT_EQ(m.LinkAt(m.LinkIndex("torso")).joint_type, JointType::kFixed);
  EXPECT_EQ(m.LinkAt(m.LinkIndex("r_upper_arm")).joint_type, JointType::kFixed);
  EXPECT_EQ(m.LinkAt(m.LinkIndex("r_hand")).joint_type, JointType::kFixed);

  // the palm moves with exactly the seven arm joints
  const std::vector<int> arm = m.ChainDofs(m.LinkIndex("l_palm_center"));
  ASSERT_EQ(arm.size(), 7u);
  for (int c = 0; c < 7; ++c) EXPECT_EQ(arm[static_cast<size_t>(c)], 6 + c);
  EXPECT_TRUE(m.DofMovesLink(m.DofIndex("l_elbow"), m.LinkIndex("l_palm")));
  EXPECT_FALSE(m.DofMovesLink(m.DofIndex("l_elbow"), m.LinkIndex("l_upper_arm")));
  EXPECT_FALSE(m.DofMovesLink(m.DofIndex("neck_pan"), m.LinkIndex("l_palm")));
  EXPECT_EQ(m.FindLink("nope"), -1);
  EXPECT_THROW(m.LinkIndex("nope"), RobotModelError);
}

TEST(HumanoidModel, LimitsAndMassesAreHuman) {
  const RobotModel m = RobotModel::Load(kHumanoid);
  for (int k = 0; k < m.NumDofs(); ++k) {
    const Link& l = m.DofLink(k);
    EXPECT_LT(l.lower, l.upper) << l.joint;
    EXPECT_GE(l.lower, -M_PI) << l.joint;
    EXPECT_LE(l.upper, M_PI) << l.joint;
    EXPECT_GT(l.upper - l.lower, 0.5) << l.joint;  // no joint almost locked
    EXPECT_GT(l.effort, 0.0) << l.joint;
    EXPECT_GT(l.velocity, 0.0) << l.joint;
    EXPECT_GT(l.mass, 0.0) << l.joint;
    EXPECT_NEAR(l.axis.norm(), 1.0, 1e-12) << l.joint;
  }
  // every joint's zero (the anatomical position) is inside its range
  EXPECT_TRUE((m.LowerLimits().array() <= 0.0).all());
  EXPECT_TRUE((m.UpperLimits().array() >= 0.0).all());
  // elbow straight at 0, bending only one way
  EXPECT_EQ(m.DofLink(m.DofIndex("l_elbow")).lower, 0.0);
  EXPECT_NEAR(m.DofLink(m.DofIndex("l_elbow")).upper, 2.5, 1e-12);

  auto mass = [&](const char* name) { return m.LinkAt(m.LinkIndex(name)).mass; };
  EXPECT_NEAR(mass("l_upper_arm"), 2.0, 1e-12);
  EXPECT_NEAR(mass("l_forearm"), 1.2, 1e-12);
  EXPECT_NEAR(mass("l_palm"), 0.45, 1e-12);
  EXPECT_EQ(mass("l_palm_center"), 0.0);
  // the upper body of a 75 kg adult: roughly 60-70% of the body mass
  EXPECT_GT(m.TotalMass(), 45.0);
  EXPECT_LT(m.TotalMass(), 60.0);
  double left = 0.0, right = 0.0;
  for (const char* n : {"l_shoulder_flex_link", "l_shoulder_abd_link", "l_upper_arm", "l_forearm",
                        "l_wrist_rot_link", "l_wrist_flex_link", "l_palm"})
    left += mass(n);
  for (const char* n : {"r_upper_arm", "r_forearm", "r_hand"}) right += mass(n);
  EXPECT_NEAR(left, right, 1e-9);       // the arms weigh the same
  EXPECT_NEAR(left, 0.05 * 75.0, 0.5);  // an arm is about 5% of the body

  // segment lengths: upper arm 0.30 m, forearm 0.26 m
  EXPECT_NEAR(m.LinkAt(m.LinkIndex("l_forearm")).X_PJ.translation().norm(), 0.30, 1e-12);
  EXPECT_NEAR(m.LinkAt(m.LinkIndex("l_wrist_rot_link")).X_PJ.translation().norm(), 0.26, 1e-12);

  // only the palm collides: a flat box, thin along its normal (+z)
  for (const Link& l : m.Links()) {
    if (l.name == "l_palm") {
      ASSERT_EQ(l.collisions.size(), 1u);
      EXPECT_EQ(l.collisions[0].type, Shape::Type::kBox);
      const Eigen::Vector3d size = l.collisions[0].size;
      EXPECT_LT(size.z(), 0.5 * std::min(size.x(), size.y()));
    } else {
      EXPECT_TRUE(l.collisions.empty()) << l.name;
    }
  }
}

// ---------------------------------------------------------------- malformed files

// a valid two-link robot, lines numbered from 1
std::string Robot(const std::string& joint_body, const std::string& joint_type = "revolute",
                  const std::string& arm_inertial =
                      "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" "
                      "izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>") {
  // clang-format off
  return "<robot name=\"t\">\n"                                // 1
         "  <link name=\"base\"/>\n"                           // 2
         "  <joint name=\"j\" type=\"" + joint_type + "\">\n"  // 3
         "    <parent link=\"base\"/>\n"                       // 4
         "    <child link=\"arm\"/>\n"                         // 5
         + joint_body +                                        // 6...
         "  </joint>\n"
         "  <link name=\"arm\">" + arm_inertial + "</link>\n"
         "</robot>\n";
  // clang-format on
}
const std::string kLimit = "    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n";

// the message of the RobotModelError the text raises
std::string ErrorOf(const std::string& xml) {
  try {
    RobotModel::Parse(xml, "test.urdf");
  } catch (const RobotModelError& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_MESSAGE(xml, prefix, part)                  \
  do {                                                     \
    const std::string msg_ = ErrorOf(xml);                 \
    EXPECT_EQ(msg_.rfind(prefix, 0), 0u) << msg_;          \
    EXPECT_NE(msg_.find(part), std::string::npos) << msg_; \
  } while (0)

TEST(MalformedUrdf, TheValidBaselineParses) {
  const RobotModel m = RobotModel::Parse(Robot(kLimit), "test.urdf");
  EXPECT_EQ(m.NumDofs(), 1);
  EXPECT_EQ(m.NumLinks(), 2);
  EXPECT_EQ(m.LinkAt(1).line, 8);
}

TEST(MalformedUrdf, MissingFile) {
  try {
    RobotModel::Load("/no/such/robot.urdf");
    FAIL() << "no error";
  } catch (const RobotModelError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/no/such/robot.urdf: cannot open robot model (URDF) (No such file or directory)");
  }
}

TEST(MalformedUrdf, BadXmlNamesTheLine) {
  // line 6 closes a tag that was never opened
  EXPECT_MESSAGE(Robot("    </limit>\n"), "test.urdf:6:", "malformed XML");
  EXPECT_MESSAGE("", "test.urdf", "malformed XML");
  EXPECT_MESSAGE("<robot name=\"t\">\n  <link name=\"a\">\n", "test.urdf:", "malformed XML");
  EXPECT_MESSAGE("<?xml version=\"1.0\"?>\n<model/>\n", "test.urdf:2:", "not <robot>");
}

TEST(MalformedUrdf, JointWithoutLimits) {
  EXPECT_MESSAGE(Robot(""), "test.urdf:3: ", "joint 'j' is revolute but has no <limit");
  EXPECT_MESSAGE(Robot("    <limit upper=\"1\" effort=\"1\" velocity=\"1\"/>\n"),
                 "test.urdf:6: ", "needs both lower and upper");
  EXPECT_MESSAGE(Robot("    <limit lower=\"1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n"),
                 "test.urdf:6: ", "is not below upper");
  EXPECT_MESSAGE(Robot("    <limit lower=\"-1\" upper=\"x\" effort=\"1\" velocity=\"1\"/>\n"),
                 "test.urdf:6: ", "upper=\"x\" is not a finite number");
  EXPECT_MESSAGE(Robot("    <limit lower=\"-1\" upper=\"1\" velocity=\"1\"/>\n"),
                 "test.urdf:6: ", "has no effort");
  // a joint that needs no limits is not supported either
  EXPECT_MESSAGE(Robot("", "continuous"), "test.urdf:3: ", "type 'continuous' is not supported");
  EXPECT_MESSAGE(Robot("    <axis xyz=\"0 0 0\"/>\n" + kLimit), "test.urdf:6: ", "<axis xyz>");
}

TEST(MalformedUrdf, MovingLinkWithoutMass) {
  EXPECT_MESSAGE(Robot(kLimit, "revolute", ""),
                 "test.urdf:8: ", "link 'arm' moves (joint 'j') but has no mass");
  EXPECT_MESSAGE(Robot(kLimit, "revolute",
                       "<inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"3\" "
                       "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
                 "test.urdf:8: ", "not physical");
}

TEST(MalformedUrdf, UrdfdomErrorsNameTheFile) {
  // a parent link that does not exist: urdfdom's own message, without a line
  std::string xml = Robot(kLimit);
  xml.replace(xml.find("link=\"base\"/>"), 13, "link=\"nowhere\"/>");
  EXPECT_MESSAGE(xml, "test.urdf: urdfdom: ", "nowhere");
  EXPECT_MESSAGE("<robot name=\"t\">\n  <link name=\"a\"/>\n  <link name=\"a\"/>\n</robot>\n",
                 "test.urdf:3: ", "link 'a' is defined twice (first on line 2)");
}

TEST(MalformedUrdf, NumbersThatMakeNoRobotAreRefused) {
  // values that parse but would put NaN into the simulation, on their element's line
  EXPECT_MESSAGE(Robot("    <axis xyz=\"1e308 1e308 1e308\"/>\n" + kLimit), "test.urdf:6: ",
                 "<axis xyz=\"1e308 1e308 1e308\">: 1e308 is outside [-1000, 1000]");
  EXPECT_MESSAGE(Robot("    <origin xyz=\"1e308 0 0\"/>\n" + kLimit),
                 "test.urdf:6: ", "1e308 is outside [-10, 10] m");
  EXPECT_MESSAGE(Robot("    <origin xyz=\"0 0 0\" rpy=\"0 1e300 0\"/>\n" + kLimit),
                 "test.urdf:6: ", "outside [-100, 100] rad");
  EXPECT_MESSAGE(Robot("    <limit lower=\"-1e200\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n"),
                 "test.urdf:6: ", "outside [-100, 100] rad");
  EXPECT_MESSAGE(Robot(kLimit, "revolute",
                       "<inertial><mass value=\"1e9\"/><inertia ixx=\"0.01\" iyy=\"0.01\" "
                       "izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
                 "test.urdf:8: ", "<mass value=\"1e9\">: 1e9 is outside [0, 10000] kg");
  EXPECT_MESSAGE(Robot(kLimit, "revolute",
                       "<inertial><mass value=\"1\"/><inertia ixx=\"1e300\" iyy=\"0.01\" "
                       "izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
                 "test.urdf:8: ", "ixx=\"1e300\"");
  EXPECT_MESSAGE(
      Robot(kLimit, "revolute", "<visual><geometry><box size=\"0.1 50 0.1\"/></geometry></visual>"),
      "test.urdf:8: ", "50 is outside [0, 10] m");
}

TEST(MalformedUrdf, APartTheGameNeedsIsNamedWithTheFileAndTheRobotsLine) {
  const RobotModel m = RobotModel::Parse("\n" + Robot(kLimit), "test.urdf");
  try {
    m.LinkIndex("l_palm");
    ADD_FAILURE() << "no error";
  } catch (const RobotModelError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test.urdf:2: the <robot> has no link 'l_palm', which the game needs");
  }
  try {
    m.DofIndex("neck_pan");
    ADD_FAILURE() << "no error";
  } catch (const RobotModelError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test.urdf:2: the <robot> has no revolute joint 'neck_pan', which the game needs");
  }
}

TEST(MalformedUrdf, ElementsNestedTooDeepAreRefusedBeforeTinyXmlRecurses) {
  std::string deep = "<robot name=\"t\">\n";
  for (int i = 0; i < 37500; ++i) deep += "<a>";
  for (int i = 0; i < 37500; ++i) deep += "</a>";
  EXPECT_MESSAGE(deep + "</robot>\n", "test.urdf:2: ", "nested more than 64 deep");
}

TEST(MalformedUrdf, MeshesAreRejected) {
  EXPECT_MESSAGE(Robot(kLimit, "revolute",
                       "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" "
                       "izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision>"
                       "<geometry><mesh filename=\"arm.stl\"/></geometry></collision>"),
                 "test.urdf:8: ", "only box, sphere and cylinder");
}

}  // namespace
}  // namespace sticky::robot
