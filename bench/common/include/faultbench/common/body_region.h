// Which ISO/TS 15066 body area a contact channel is judged against: set by
// a case (task layer), read by the gate's checks.
#pragma once

#include <string>

namespace faultbench {

/// Which ISO/TS 15066 body area a contact channel is judged against.
struct RegionAssignment {
  /// Contact channel name ("human", "plate", ...).
  std::string channel;
  /// Body area number of ISO/TS 15066 Table A.2 (1-29), e.g. 22 = palm.
  int area_number = 0;
};

}  // namespace faultbench
