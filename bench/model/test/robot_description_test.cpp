// Loading and validating URDF files: the Panda's numbers against an
// independent transcription of the references, and every error path.
#include "faultbench/model/robot_description.h"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "faultbench/common/error.h"
#include "scratch_dir.h"

namespace faultbench {
namespace {

using ::testing::HasSubstr;

// Throws InputError whose message contains every fragment.
template <typename F>
void ExpectInputError(F&& f, const std::vector<std::string>& fragments) {
  try {
    f();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    for (const std::string& fragment : fragments) EXPECT_THAT(e.what(), HasSubstr(fragment));
  }
}

// `text` as the file `name` in the test's scratch folder.
std::filesystem::path WriteTemp(const testing::ScratchDir& dir, const std::string& name,
                                const std::string& text) {
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

// Gaz et al. 2019 supplementary Table VIII/IX p-hat (masses and COMs) and
// Franka's joint limits, transcribed again here from the papers and Franka's
// documentation, independently of urdf/generate_panda_drill.py.
struct LinkRef {
  double mass;
  double cx, cy, cz;
};
constexpr LinkRef kGaz[7] = {
    {4.970684, 0.003875, 0.002081, -0.04762},  {0.646926, -0.003141, -0.02872, 0.003495},
    {3.228604, 0.027518, 0.039252, -0.066502}, {3.587895, -0.05317, 0.104419, 0.027454},
    {1.225946, -0.011953, 0.041065, -0.038437}, {1.666555, 0.060149, -0.014117, -0.010517},
    {0.735522, 0.010517, -0.004252, 0.061597}};
constexpr double kLower[7] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
constexpr double kUpper[7] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
constexpr double kEffort[7] = {87, 87, 87, 87, 12, 12, 12};
constexpr double kVelocity[7] = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};

TEST(PandaUrdf, NumbersMatchReferenceData) {
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  ASSERT_EQ(robot.num_joints(), 7);
  for (int i = 0; i < 6; ++i) {  // links 1-6 carry only their own inertial
    const ChainBody& body = robot.bodies[i + 1];
    EXPECT_EQ(body.link, "panda_link" + std::to_string(i + 1));
    EXPECT_DOUBLE_EQ(body.mass.mass_kg, kGaz[i].mass) << body.link;
    EXPECT_NEAR(body.mass.com_m.x(), kGaz[i].cx, 1e-12) << body.link;
    EXPECT_NEAR(body.mass.com_m.y(), kGaz[i].cy, 1e-12) << body.link;
    EXPECT_NEAR(body.mass.com_m.z(), kGaz[i].cz, 1e-12) << body.link;
  }
  for (int i = 0; i < 7; ++i) {
    const ChainBody& body = robot.bodies[i + 1];
    EXPECT_EQ(body.joint, "panda_joint" + std::to_string(i + 1));
    EXPECT_DOUBLE_EQ(body.lower, kLower[i]);
    EXPECT_DOUBLE_EQ(body.upper, kUpper[i]);
    EXPECT_DOUBLE_EQ(body.effort_limit, kEffort[i]);
    EXPECT_DOUBLE_EQ(body.velocity_limit, kVelocity[i]);
  }
  // Link 7 carries link 7 (Gaz) + the drill merged through fixed joints.
  const ChainBody& last = robot.bodies[7];
  EXPECT_NEAR(last.mass.mass_kg, kGaz[6].mass + 1.49, 1e-12);
  // Drill: documented 1.3-1.6 kg, its own rigid body in the URDF.
  const auto& [drill_body, link7_T_drill] = robot.Frame("drill");
  EXPECT_EQ(drill_body, 7);
  EXPECT_NEAR(link7_T_drill.translation().z(), 0.107, 1e-15);  // flange, Franka DH
  const auto& [tcp_body, link7_T_tcp] = robot.Frame("tcp");
  EXPECT_EQ(tcp_body, 7);
  EXPECT_NEAR(link7_T_tcp.translation().z(), 0.107 + 0.255, 1e-15);
  // Combined COM by hand: (m7 c7 + m_d c_d) / (m7 + m_d), drill COM z from
  // the part table in urdf/README.md = 0.0810235 + 0.107.
  const double m7 = kGaz[6].mass, md = 1.49;
  EXPECT_NEAR(last.mass.com_m.z(), (m7 * kGaz[6].cz + md * (0.107 + 0.08102348993288591)) / (m7 + md),
              1e-12);
}

TEST(PandaUrdf, ToolTipIsASinglePointCapsule) {
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  const ChainBody& last = robot.bodies[7];
  int capsules_reaching_tip = 0;
  const Eigen::Vector3d tip = robot.Frame("tcp").second.translation();
  for (const CollisionShape& s : last.shapes) {
    Eigen::Vector3d lowest = s.pose * Eigen::Vector3d(0, 0, 0.5 * s.length_m);
    if (s.kind == CollisionShape::Kind::kCapsule &&
        (lowest + s.pose.linear().col(2) * s.radius_m - tip).norm() < 1e-12) {
      ++capsules_reaching_tip;
    }
  }
  EXPECT_EQ(capsules_reaching_tip, 1);
}

TEST(RobotDescription, MissingFileNamesThePath) {
  ExpectInputError([] { LoadRobotDescription("/nonexistent/robot.urdf", "base"); },
                   {"/nonexistent/robot.urdf", "cannot open URDF file"});
}

TEST(RobotDescription, MalformedFileNamesThePathAndParserReason) {
  const testing::ScratchDir dir("robot_description");
  const auto path = WriteTemp(dir, "malformed.urdf", "<robot name=\"x\"><link name=\"a\"></robot");
  ExpectInputError([&] { LoadRobotDescription(path, "a"); },
                   {path.string(), "malformed URDF"});
}

constexpr const char* kTwoLink = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <link name="arm">%INERTIAL%</link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="10"/>
  </joint>
</robot>)";

std::string TwoLink(const std::string& inertial) {
  std::string text = kTwoLink;
  text.replace(text.find("%INERTIAL%"), 10, inertial);
  return text;
}

TEST(RobotDescription, ZeroMassMovingLinkNamesTheLink) {
  const testing::ScratchDir dir("robot_description");
  const auto path = WriteTemp(dir, "zero_mass.urdf", TwoLink(""));
  ExpectInputError([&] { LoadRobotDescription(path, "base"); },
                   {path.string(), "<link name=\"arm\">", "mass 0", "j1", "mass > 0"});
}

TEST(RobotDescription, UnphysicalInertiaNamesTheLink) {
  const testing::ScratchDir dir("robot_description");
  const auto path = WriteTemp(dir,
      "triangle.urdf",
      TwoLink("<inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" "
              "ixz=\"0\" iyz=\"0\"/></inertial>"));
  ExpectInputError([&] { LoadRobotDescription(path, "base"); },
                   {path.string(), "<link name=\"arm\">", "triangle inequality"});
}

TEST(RobotDescription, UnknownBaseLinkNamesTheLink) {
  ExpectInputError([] { LoadRobotDescription(DefaultUrdfPath(), "panda_base"); },
                   {DefaultUrdfPath().string(), "base link 'panda_base' not found"});
}

TEST(RobotDescription, UnknownFrameNamesTheFrameAndListsKnownOnes) {
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  ExpectInputError([&] { robot.Frame("panda_hand_tcp"); },
                   {DefaultUrdfPath().string(), "frame 'panda_hand_tcp' not found", "tcp"});
}

TEST(RobotDescription, MeshGeometryIsRejectedWithTheElement) {
  const testing::ScratchDir dir("robot_description");
  const auto path = WriteTemp(dir,
      "mesh.urdf",
      TwoLink("<inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" "
              "ixz=\"0\" iyz=\"0\"/></inertial><collision name=\"shell\"><geometry><mesh "
              "filename=\"a.stl\"/></geometry></collision>"));
  ExpectInputError([&] { LoadRobotDescription(path, "base"); },
                   {path.string(), "<collision name=\"shell\">", "mesh"});
}

}  // namespace
}  // namespace faultbench
