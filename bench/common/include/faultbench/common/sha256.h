// SHA-256 (FIPS 180-4) through OpenSSL's libcrypto (Debian libssl-dev): file
// hashes of the manifest, golden checksums, trace fingerprints.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace faultbench {

/// Lower-case hex SHA-256 digest of `data`.
std::string Sha256Hex(std::string_view data);

/// Incremental SHA-256: Update() any number of times, then HexDigest()
/// once. Throws InternalError if libcrypto reports a failure.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Update(const void* data, std::size_t bytes);
  void Update(std::string_view text) { Update(text.data(), text.size()); }
  /// Lower-case hex digest of everything passed to Update(); the object
  /// cannot be updated afterwards.
  std::string HexDigest();

 private:
  struct Context;
  std::unique_ptr<Context> context_;
  bool finished_ = false;
};

}  // namespace faultbench
