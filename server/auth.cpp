// Bearer tokens: OpenSSL RAND_bytes for generation, EVP SHA-256 for the stored hash.
#include "auth.h"

#include <openssl/evp.h>
#include <openssl/rand.h>

#include <cctype>
#include <stdexcept>

namespace mudcrack::server {

std::string NewToken() {
  unsigned char raw[32];
  if (RAND_bytes(raw, sizeof raw) != 1) throw std::runtime_error("RAND_bytes failed: no entropy for a token");
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string out = "mct_";
  // base64url without padding
  uint32_t acc = 0;
  int bits = 0;
  for (unsigned char b : raw) {
    acc = (acc << 8) | b;
    bits += 8;
    while (bits >= 6) {
      bits -= 6;
      out += kAlphabet[(acc >> bits) & 0x3F];
    }
  }
  if (bits > 0) out += kAlphabet[(acc << (6 - bits)) & 0x3F];
  return out;
}

std::string HashToken(std::string_view token) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(token.data(), token.size(), md, &len, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 failed");
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * len);
  for (unsigned int k = 0; k < len; ++k) {
    out += kHex[md[k] >> 4];
    out += kHex[md[k] & 0xF];
  }
  return out;
}

ServiceStatus ValidateUserName(const std::string& name) {
  bool ok = !name.empty() && name.size() <= 64 && std::isalnum(static_cast<unsigned char>(name[0]));
  for (char ch : name)
    ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '-');
  if (!ok) return ServiceStatus::BadField("name", "a user name is 1–64 characters of A–Z a–z 0–9 . _ -, starting with a letter or digit");
  return ServiceStatus::Ok();
}

ServiceStatus Authenticator::Authenticate(std::string_view authorization, User* out) const {
  auto unauth = [](const char* why) { return ServiceStatus::Error(ErrorCode::kUnauthenticated, why); };
  if (authorization.empty()) return unauth("no token: send the metadata 'authorization: Bearer <token>'");
  constexpr std::string_view kScheme = "bearer ";
  if (authorization.size() <= kScheme.size()) return unauth("malformed authorization: expected 'Bearer <token>'");
  for (size_t k = 0; k < kScheme.size(); ++k)
    if (std::tolower(static_cast<unsigned char>(authorization[k])) != kScheme[k])
      return unauth("malformed authorization: expected 'Bearer <token>'");
  std::string_view token = authorization.substr(kScheme.size());
  while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
  while (!token.empty() && (token.back() == ' ' || token.back() == '\r' || token.back() == '\n')) token.remove_suffix(1);
  if (token.empty() || token.size() > 256) return unauth("malformed token");
  ServiceStatus st = store_->FindUserByTokenHash(HashToken(token), out);
  if (st.code == ErrorCode::kNotFound) return unauth("invalid token");
  return st;
}

}  // namespace mudcrack::server
