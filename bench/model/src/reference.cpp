#include "faultbench/model/reference.h"

namespace faultbench {

std::string_view TaskPhaseName(TaskPhase phase) {
  switch (phase) {
    case TaskPhase::kHold: return "hold";
    case TaskPhase::kEngage: return "engage";
    case TaskPhase::kUnscrew: return "unscrew";
    case TaskPhase::kRelease: return "release";
    case TaskPhase::kInteraction: return "interaction";
  }
  return "unknown";
}

}  // namespace faultbench
