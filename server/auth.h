// Per-user bearer tokens: generation (OpenSSL CSPRNG), hashing (SHA-256; only the hash is stored) and
// authentication of an `authorization: Bearer <token>` value against the store's users.
#ifndef MUDCRACK_SERVER_AUTH_H_
#define MUDCRACK_SERVER_AUTH_H_

#include <string>
#include <string_view>

#include "job_types.h"
#include "metadata_store.h"
#include "service_status.h"

namespace mudcrack::server {

// A fresh token: "mct_" followed by 43 base64url characters (256 random bits).
std::string NewToken();
// Lower-case hex SHA-256 of the token.
std::string HashToken(std::string_view token);
// Checks a user name: 1–64 characters of [A-Za-z0-9._-], starting with a letter or digit.
ServiceStatus ValidateUserName(const std::string& name);

// Thread safe (the store is).
class Authenticator {
 public:
  explicit Authenticator(MetadataStore* store) : store_(store) {}
  // `authorization` is the header's value ("Bearer <token>"; the scheme is case-insensitive).
  // kUnauthenticated when it is missing, malformed or unknown.
  ServiceStatus Authenticate(std::string_view authorization, User* out) const;

 private:
  MetadataStore* store_;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_AUTH_H_
