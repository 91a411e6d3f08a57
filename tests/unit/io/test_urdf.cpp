// URDF chains (io/urdf.hpp, robot/chain.hpp): the B21r's URDF against its DH file, analytic
// chains with prismatic, continuous and fixed joints, and every refusal naming the link or joint.
#include "arplace/io/urdf.hpp"

#include "arplace/base/error.hpp"
#include "arplace/base/random.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/robot_yaml.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace arplace {
namespace {

const std::string kRoot = ARPLACE_SOURCE_DIR;

double uniformIn(Random& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }

// A torso (prismatic along z) carrying a continuous shoulder and a revolute elbow, with fixed
// joints between them and to the tool.
const char* kTorsoArm = R"(<?xml version="1.0"?>
<robot name="torso_arm">
  <link name="base"/>
  <link name="torso"/>
  <link name="mount"/>
  <link name="upper"/>
  <link name="fore"/>
  <link name="tool"/>
  <link name="camera"/>
  <joint name="lift" type="prismatic">
    <parent link="base"/><child link="torso"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.3" effort="100" velocity="0.1"/>
  </joint>
  <joint name="mount_joint" type="fixed">
    <parent link="torso"/><child link="mount"/>
    <origin xyz="0.1 0 0.2" rpy="0 0 0"/>
  </joint>
  <joint name="shoulder" type="continuous">
    <parent link="mount"/><child link="upper"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/><axis xyz="0 0 2"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="fore"/><child link="tool"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="base"/><child link="camera"/>
    <origin xyz="0 0 1.5" rpy="0 0 0"/>
  </joint>
</robot>
)";

TEST(UrdfChain, ThePlanarTorsoArmHasItsAnalyticForwardKinematics) {
  const KinematicChain chain = io::parseUrdfChain(kTorsoArm, "torso_arm.urdf", "base", "tool");
  ASSERT_EQ(chain.joints.size(), 3u);  // the fixed joints are folded in
  EXPECT_EQ(chain.joints[0].name, "lift");
  EXPECT_EQ(chain.joints[0].type, JointType::Prismatic);
  EXPECT_TRUE(chain.joints[1].continuous);
  EXPECT_EQ(chain.joints[2].axis, Eigen::Vector3d::UnitZ());  // normalised
  EXPECT_EQ(chain.joints[2].upper, 2.0);
  Random rng(3);
  for (int k = 0; k < 50; ++k) {
    const double lift = uniformIn(rng, 0.0, 0.3), a = uniformIn(rng, -4.0, 4.0), b = uniformIn(rng, -2.0, 2.0);
    const Eigen::Isometry3d t = forwardKinematics(chain, Eigen::Vector3d(lift, a, b));
    // Two links of 0.4 and 0.3 m turning about z, 0.1 m in front of a torso at 0.7 + lift.
    const Eigen::Vector3d expected(0.1 + 0.4 * std::cos(a) + 0.3 * std::cos(a + b), 0.4 * std::sin(a) + 0.3 * std::sin(a + b),
                                   0.7 + lift);
    EXPECT_LT((t.translation() - expected).norm(), 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(t.linear()).angle(), std::abs(std::remainder(a + b, 2.0 * kPi)), 1e-9);
  }
}

TEST(UrdfChain, AHeldJointIsFoldedInAtItsValue) {
  const KinematicChain held = io::parseUrdfChain(kTorsoArm, "torso_arm.urdf", "base", "tool", {{"lift", 0.2}});
  ASSERT_EQ(held.joints.size(), 2u);
  const KinematicChain free = io::parseUrdfChain(kTorsoArm, "torso_arm.urdf", "base", "tool");
  const Eigen::Isometry3d a = forwardKinematics(held, Eigen::Vector2d(0.5, -0.3));
  const Eigen::Isometry3d b = forwardKinematics(free, Eigen::Vector3d(0.2, 0.5, -0.3));
  EXPECT_LT((a.matrix() - b.matrix()).norm(), 1e-12);
}

TEST(UrdfChain, TheB21rUrdfGivesTheForwardKinematicsOfItsDhFile) {
  const RobotDescription robot = io::loadRobot(kRoot + "/robots/b21r.yaml");
  // The committed URDF is what tools/make_b21r_urdf.cpp writes.
  EXPECT_EQ(io::readFile(kRoot + "/robots/b21r.urdf"), io::robotToUrdf(robot));
  Random rng(11);
  for (const ArmDescription& arm : robot.arms) {
    SCOPED_TRACE(arm.name);
    const KinematicChain chain = io::loadUrdfChain(kRoot + "/robots/b21r.urdf", "base_link", arm.name + "_tool");
    ASSERT_EQ(chain.joints.size(), arm.joints.size());
    for (std::size_t i = 0; i < arm.joints.size(); ++i) {
      EXPECT_EQ(chain.joints[i].lower, arm.joints[i].minAngle);
      EXPECT_EQ(chain.joints[i].upper, arm.joints[i].maxAngle);
    }
    double worst = 0.0;
    for (int k = 0; k < 200; ++k) {
      Eigen::VectorXd q(static_cast<Eigen::Index>(arm.joints.size()));
      for (Eigen::Index i = 0; i < q.size(); ++i)
        q(i) = uniformIn(rng, arm.joints[static_cast<std::size_t>(i)].minAngle,
                         arm.joints[static_cast<std::size_t>(i)].maxAngle);
      const Eigen::Isometry3d dh = forwardKinematics(arm, q);
      worst = std::max(worst, (forwardKinematics(chain, q).matrix() - dh.matrix()).cwiseAbs().maxCoeff());
      worst = std::max(worst, (forwardKinematics(chainFromDh(arm), q).matrix() - dh.matrix()).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-9);
  }
}

void expectRefused(const std::string& xml, const std::string& base, const std::string& tip,
                   const std::map<std::string, double>& fixed, const std::string& field, const std::string& words) {
  try {
    io::parseUrdfChain(xml, "robot.urdf", base, tip, fixed);
    ADD_FAILURE() << "accepted; expected: " << words;
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("robot.urdf"));
    EXPECT_THAT(e.what(), testing::HasSubstr(field));
    EXPECT_THAT(e.what(), testing::HasSubstr(words));
  }
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(UrdfChain, EveryRefusalNamesTheFileAndTheLinkOrJoint) {
  expectRefused("<robot name='x'><link name='a'/>", "a", "a", {}, "urdf", "not a URDF urdfdom can read");
  expectRefused("not xml at all", "a", "a", {}, "urdf", "not a URDF");
  expectRefused(kTorsoArm, "nope", "tool", {}, "link nope", "no such link (base link; the URDF has: base, camera");
  expectRefused(kTorsoArm, "base", "hand", {}, "link hand", "no such link (tip link");
  expectRefused(kTorsoArm, "torso", "camera", {}, "link camera", "not below the base link 'torso'");
  expectRefused(kTorsoArm, "base", "tool", {{"elbow", 3.0}}, "joint elbow", "fixed at 3, outside its limits [-2, 2]");
  expectRefused(kTorsoArm, "base", "tool", {{"camera_joint", 0.0}}, "joint camera_joint", "is held fixed but is not");
  expectRefused(replaced(kTorsoArm, "<axis xyz=\"0 0 2\"/>", "<axis xyz=\"0 0 0\"/>"), "base", "tool", {},
                "joint elbow", "the axis is zero");
  expectRefused(replaced(kTorsoArm, "type=\"continuous\"", "type=\"planar\""), "base", "tool", {}, "joint shoulder",
                "floating, planar");
  // urdfdom's own reason for a revolute joint without limits.
  expectRefused(replaced(kTorsoArm, "<limit lower=\"-2\" upper=\"2\" effort=\"10\" velocity=\"1\"/>", ""), "base",
                "tool", {}, "urdf", "limit");
  const std::string mimic = replaced(kTorsoArm, "<limit lower=\"-2\" upper=\"2\" effort=\"10\" velocity=\"1\"/>",
                                     "<limit lower=\"-2\" upper=\"2\" effort=\"10\" velocity=\"1\"/><mimic joint=\"lift\"/>");
  expectRefused(mimic, "base", "tool", {}, "joint elbow", "mimics joint 'lift'");
  EXPECT_EQ(io::parseUrdfChain(mimic, "robot.urdf", "base", "tool", {{"elbow", 0.5}}).joints.size(), 2u);
}

}  // namespace
}  // namespace arplace
