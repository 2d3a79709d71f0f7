#include "faultbench/common/sha256.h"

#include <openssl/evp.h>

#include "faultbench/common/error.h"

namespace faultbench {

struct Sha256::Context {
  EVP_MD_CTX* ctx = nullptr;
  ~Context() { EVP_MD_CTX_free(ctx); }
};

Sha256::Sha256() : context_(std::make_unique<Context>()) {
  context_->ctx = EVP_MD_CTX_new();
  FB_CHECK(context_->ctx != nullptr, "libcrypto: EVP_MD_CTX_new failed");
  FB_CHECK(EVP_DigestInit_ex(context_->ctx, EVP_sha256(), nullptr) == 1,
           "libcrypto: EVP_DigestInit_ex(SHA-256) failed");
}

Sha256::~Sha256() = default;

void Sha256::Update(const void* data, std::size_t bytes) {
  FB_CHECK(!finished_, "SHA-256 updated after its digest was taken");
  if (bytes == 0) return;
  FB_CHECK(EVP_DigestUpdate(context_->ctx, data, bytes) == 1, "libcrypto: EVP_DigestUpdate failed");
}

std::string Sha256::HexDigest() {
  FB_CHECK(!finished_, "SHA-256 digest taken twice");
  finished_ = true;
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  FB_CHECK(EVP_DigestFinal_ex(context_->ctx, digest, &size) == 1 && size == 32,
           "libcrypto: EVP_DigestFinal_ex failed");
  static const char kHex[] = "0123456789abcdef";
  std::string out(64, '0');
  for (unsigned int i = 0; i < 32; ++i) {
    out[2 * i] = kHex[digest[i] >> 4];
    out[2 * i + 1] = kHex[digest[i] & 0xf];
  }
  return out;
}

std::string Sha256Hex(std::string_view data) {
  Sha256 h;
  h.Update(data);
  return h.HexDigest();
}

}  // namespace faultbench
