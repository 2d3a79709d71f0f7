// SHA-256 (FIPS 180-4) of a byte string, for trace hashes.
#pragma once

#include <string>
#include <string_view>

namespace faultbench {

/// Lower-case hex SHA-256 digest of `data`.
std::string Sha256Hex(std::string_view data);

}  // namespace faultbench
