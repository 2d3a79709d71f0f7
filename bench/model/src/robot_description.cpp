#include "faultbench/model/robot_description.h"

#include <fstream>
#include <mutex>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "faultbench/common/data_paths.h"
#include "faultbench/common/error.h"
#include "faultbench/common/strict_json.h"

namespace faultbench {
namespace {

// Collects urdfdom's console_bridge messages so that a parse failure can be
// reported with the parser's own reason instead of being printed to stderr.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*,
           int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages_.empty()) messages_ += "; ";
      messages_ += text;
    }
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

// console_bridge's handler is process-global: parse one file at a time.
std::mutex& ParseMutex() {
  static std::mutex mutex;
  return mutex;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  double qx = 0, qy = 0, qz = 0, qw = 1;
  pose.rotation.getQuaternion(qx, qy, qz, qw);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

std::string Where(const std::filesystem::path& file, const std::string& element) {
  return file.string() + ": " + element + ": ";
}

MassProperties LinkMass(const std::filesystem::path& file, const urdf::Link& link) {
  MassProperties m;
  if (!link.inertial) return m;
  const urdf::Inertial& in = *link.inertial;
  const std::string where = Where(file, "<link name=\"" + link.name + "\"><inertial>");
  if (!(in.mass >= 0.0)) {
    throw InputError(where + "mass = " + std::to_string(in.mass) + ": must be >= 0 kg");
  }
  Eigen::Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Isometry3d origin = ToIsometry(in.origin);
  m.mass_kg = in.mass;
  m.com_m = origin.translation();
  m.inertia_kg_m2 = origin.linear() * inertia * origin.linear().transpose();
  return m;
}

// Combines b (given in a frame at pose `a_T_b` in a's frame) into a.
void Accumulate(MassProperties& a, const MassProperties& b, const Eigen::Isometry3d& a_T_b) {
  if (b.mass_kg <= 0.0) return;
  const double total = a.mass_kg + b.mass_kg;
  const Eigen::Vector3d b_com = a_T_b * b.com_m;
  const Eigen::Vector3d com = (a.mass_kg * a.com_m + b.mass_kg * b_com) / total;
  auto shifted = [&](double mass, const Eigen::Matrix3d& inertia, const Eigen::Vector3d& c) {
    const Eigen::Vector3d d = c - com;  // parallel-axis theorem
    return Eigen::Matrix3d(inertia + mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() -
                                              d * d.transpose()));
  };
  const Eigen::Matrix3d b_inertia = a_T_b.linear() * b.inertia_kg_m2 * a_T_b.linear().transpose();
  a.inertia_kg_m2 = shifted(a.mass_kg, a.inertia_kg_m2, a.com_m) +
                    shifted(b.mass_kg, b_inertia, b_com);
  a.com_m = com;
  a.mass_kg = total;
}

void AddShapes(const std::filesystem::path& file, const urdf::Link& link,
               const Eigen::Isometry3d& body_T_link, std::vector<CollisionShape>& shapes) {
  for (const auto& collision : link.collision_array) {
    if (!collision || !collision->geometry) continue;
    CollisionShape shape;
    shape.name = collision->name;
    shape.pose = body_T_link * ToIsometry(collision->origin);
    const std::string where =
        Where(file, "<link name=\"" + link.name + "\"><collision name=\"" + collision->name + "\">");
    switch (collision->geometry->type) {
      case urdf::Geometry::SPHERE:
        shape.kind = CollisionShape::Kind::kSphere;
        shape.radius_m = static_cast<const urdf::Sphere&>(*collision->geometry).radius;
        break;
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*collision->geometry);
        shape.kind = CollisionShape::Kind::kBox;
        shape.box_size_m = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*collision->geometry);
        shape.kind = shape.name.rfind("capsule", 0) == 0 ? CollisionShape::Kind::kCapsule
                                                         : CollisionShape::Kind::kCylinder;
        shape.radius_m = cyl.radius;
        shape.length_m = cyl.length;
        break;
      }
      default:
        throw InputError(where + "geometry type mesh: only sphere, box and cylinder "
                                 "(or a capsule-named cylinder) are supported");
    }
    if (!(shape.radius_m >= 0.0) || !(shape.length_m >= 0.0) ||
        !(shape.box_size_m.minCoeff() >= 0.0)) {
      throw InputError(where + "negative dimension: sizes must be >= 0 m");
    }
    shapes.push_back(shape);
  }
}

void ValidateInertia(const std::filesystem::path& file, const ChainBody& body) {
  const std::string where = Where(file, "<link name=\"" + body.link + "\">");
  if (!(body.mass.mass_kg > 0.0)) {
    std::ostringstream out;
    out << where << "mass " << body.mass.mass_kg << " kg on a link moved by joint '" << body.joint
        << "' (including links fixed to it): every moving link needs mass > 0";
    throw InputError(out.str());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(body.mass.inertia_kg_m2);
  const Eigen::Vector3d p = eig.eigenvalues();
  const double tol = 1e-12 * p.cwiseAbs().maxCoeff();
  if (!(p.minCoeff() > 0.0) || p(0) + p(1) < p(2) - tol) {
    std::ostringstream out;
    out << where << "principal moments of inertia (" << p.transpose()
        << ") kg·m²: must be > 0 and satisfy the triangle inequality";
    throw InputError(out.str());
  }
}

}  // namespace

const std::pair<int, Eigen::Isometry3d>& RobotDescription::Frame(const std::string& name) const {
  auto it = frames.find(name);
  if (it == frames.end()) {
    std::vector<std::string> known;
    for (const auto& [frame, unused] : frames) known.push_back(frame);
    throw InputError(source.string() + ": frame '" + name + "' not found: known links are " +
                     Join(known));
  }
  return it->second;
}

Eigen::VectorXd RobotDescription::EffortLimits() const {
  Eigen::VectorXd limits(num_joints());
  for (int i = 0; i < num_joints(); ++i) limits(i) = bodies[i + 1].effort_limit;
  return limits;
}

RobotDescription LoadRobotDescription(const std::filesystem::path& urdf_path,
                                      const std::string& base_link) {
  std::ifstream in(urdf_path);
  if (!in) throw InputError(urdf_path.string() + ": cannot open URDF file");
  std::stringstream buffer;
  buffer << in.rdbuf();

  urdf::ModelInterfaceSharedPtr model;
  {
    std::lock_guard<std::mutex> lock(ParseMutex());
    CapturingOutputHandler handler;
    console_bridge::useOutputHandler(&handler);
    model = urdf::parseURDF(buffer.str());
    console_bridge::restorePreviousOutputHandler();
    if (!model) {
      throw InputError(urdf_path.string() + ": malformed URDF: " +
                       (handler.messages().empty() ? std::string("parser rejected the document")
                                                   : handler.messages()));
    }
  }

  RobotDescription robot;
  robot.source = urdf_path;
  urdf::LinkConstSharedPtr base = model->getLink(base_link);
  if (!base) {
    throw InputError(urdf_path.string() + ": base link '" + base_link +
                     "' not found in <robot name=\"" + model->getName() + "\">");
  }

  // Walk the tree from the base. `Visit` merges a link into body `body` at
  // pose `body_T_link`, then follows its child joints.
  robot.bodies.push_back(ChainBody{});
  robot.bodies[0].link = base->name;
  struct Pending {
    urdf::LinkConstSharedPtr link;
    int body;
    Eigen::Isometry3d body_T_link;
  };
  std::vector<Pending> stack{{base, 0, Eigen::Isometry3d::Identity()}};
  while (!stack.empty()) {
    Pending cur = stack.back();
    stack.pop_back();
    ChainBody& body = robot.bodies[cur.body];
    Accumulate(body.mass, LinkMass(urdf_path, *cur.link), cur.body_T_link);
    AddShapes(urdf_path, *cur.link, cur.body_T_link, body.shapes);
    robot.frames[cur.link->name] = {cur.body, cur.body_T_link};

    int movable_children = 0;
    for (const auto& joint : cur.link->child_joints) {
      urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
      const Eigen::Isometry3d origin = ToIsometry(joint->parent_to_joint_origin_transform);
      const std::string where = Where(urdf_path, "<joint name=\"" + joint->name + "\">");
      if (joint->type == urdf::Joint::FIXED) {
        stack.push_back({child, cur.body, cur.body_T_link * origin});
        continue;
      }
      if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::PRISMATIC) {
        throw InputError(where + "type is not revolute, prismatic or fixed: "
                                 "only those joint types are supported");
      }
      if (++movable_children > 1 || cur.body + 1 != static_cast<int>(robot.bodies.size())) {
        throw InputError(where + "the actuated joints branch: the robot must be one serial "
                                 "chain (move extra links to fixed joints or remove them)");
      }
      if (!joint->limits) throw InputError(where + "missing <limit>: required for actuated joints");
      ChainBody next;
      next.link = child->name;
      next.joint = joint->name;
      next.joint_kind = joint->type == urdf::Joint::REVOLUTE ? JointKind::kRevolute
                                                             : JointKind::kPrismatic;
      next.parent_T_joint = cur.body_T_link * origin;
      next.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
      if (!(next.axis.norm() > 0.5)) {
        throw InputError(where + "<axis> has zero length: must be a unit vector");
      }
      next.axis.normalize();
      next.lower = joint->limits->lower;
      next.upper = joint->limits->upper;
      next.velocity_limit = joint->limits->velocity;
      next.effort_limit = joint->limits->effort;
      if (!(next.lower <= next.upper) || !(next.effort_limit > 0.0) ||
          !(next.velocity_limit > 0.0)) {
        throw InputError(where + "<limit> needs lower <= upper, effort > 0 and velocity > 0");
      }
      robot.bodies.push_back(next);
      stack.push_back({child, static_cast<int>(robot.bodies.size()) - 1,
                       Eigen::Isometry3d::Identity()});
    }
  }
  if (robot.num_joints() == 0) {
    throw InputError(urdf_path.string() + ": no actuated joint below base link '" + base_link +
                     "'");
  }
  for (int i = 1; i < static_cast<int>(robot.bodies.size()); ++i) {
    ValidateInertia(urdf_path, robot.bodies[i]);
  }
  return robot;
}

std::filesystem::path DefaultUrdfPath() { return DataFile("urdf/panda_drill.urdf"); }

}  // namespace faultbench
