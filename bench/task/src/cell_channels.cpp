#include "faultbench/task/cell_channels.h"

#include <numbers>

namespace faultbench {

const std::vector<std::string>& CellChannelNames() {
  static const std::vector<std::string> names = {"bench", "plate", "head",
                                                 "recess", "human", "hand_plate"};
  return names;
}

const std::vector<std::string>& HumanContactChannelNames() {
  static const std::vector<std::string> names = {"human", "hand_plate"};
  return names;
}

std::vector<std::string> CellChannelNames(const CellParams& cell) {
  std::vector<std::string> names;
  for (const std::string& channel : CellChannelNames()) {
    if (channel == "hand_plate" && !cell.plate_hand.enabled) continue;
    names.push_back(channel);
  }
  return names;
}

std::map<std::string, double> ContactAreasCm2(const CellParams& cell) {
  constexpr double kCm2PerM2 = 1e4;
  const double tip_cm2 = std::numbers::pi * kBitTipRadius_m * kBitTipRadius_m * kCm2PerM2;
  std::map<std::string, double> areas;
  for (const std::string& channel : CellChannelNames()) {
    areas[channel] = channel == "human" ? cell.hand_contact_area_cm2 : tip_cm2;
  }
  return areas;
}

}  // namespace faultbench
