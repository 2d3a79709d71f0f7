#include "faultbench/common/limit_violation.h"

#include <cmath>
#include <sstream>

namespace faultbench {

std::string LimitViolation::Describe() const {
  std::ostringstream out;
  out << (kind == Kind::kTorque ? "joint torque" : "joint torque rate") << " limit at t = "
      << time_s << " s: joint " << joint + 1 << " |" << (kind == Kind::kTorque ? "tau" : "dtau/dt")
      << "| = " << std::abs(value) << (kind == Kind::kTorque ? " N·m" : " N·m/s") << " > "
      << limit << (kind == Kind::kTorque ? " N·m" : " N·m/s")
      << " (the robot's reflex stops the motion)";
  return out.str();
}

}  // namespace faultbench
