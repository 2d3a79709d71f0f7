// The contact channels of the unscrewing work cell and their contact areas:
// facts of the cell that the case loader (body-area assignments), the trace
// (f_<channel>_* columns) and the ISO/TS 15066 pressure checks read.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

/// Radius of the bit tip, m: whatever the bit touches (bench, plate, head,
/// recess, a body part resting on the plate) is touched over a disc of this
/// radius (PH2 bit, 2.5 mm).
inline constexpr double kBitTipRadius_m = 0.0025;

/// Every contact channel a cell can have, in trace order: the workbench
/// ("bench", the work cell of sim), then "plate", "head", "recess", "human"
/// (always present), then "hand_plate" (the body part resting on the plate,
/// CellParams::plate_hand; present only when enabled). The case loader
/// accepts body regions for these names.
const std::vector<std::string>& CellChannelNames();

/// The channels of CellChannelNames() on which a person's body touches the
/// robot or its tool, in trace order: "human" (the push on the drill
/// housing) and "hand_plate" (the body part resting on the plate).
const std::vector<std::string>& HumanContactChannelNames();

/// The channels a cell built with `cell` has, in trace order.
std::vector<std::string> CellChannelNames(const CellParams& cell);

/// Contact area per channel of CellChannelNames(), cm²: the palm on the
/// drill housing (CellParams::hand_contact_area_cm2) for "human", the bit
/// tip's disc (π kBitTipRadius_m²) for every other channel, "hand_plate"
/// included (the bit tip is what lands on the resting body part).
std::map<std::string, double> ContactAreasCm2(const CellParams& cell);

}  // namespace faultbench
