// MetadataStore: users — add, re-token, remove, find by token hash, list (contract in metadata_store.h).
#include "metadata_store.h"

#include "store_rows.h"

namespace mudcrack::server {

using sql::Stmt;
using sql::StoreError;

ServiceStatus MetadataStore::AddUser(const std::string& name, const std::string& token_hash, bool admin, User* out) {
  return Write([&] {
    {
      Stmt q(writer_, "SELECT 1 FROM users WHERE name = ?");
      q.Bind(1, name);
      if (q.Step()) return ServiceStatus::Error(ErrorCode::kAlreadyExists, "user '" + name + "' already exists");
    }
    int64_t now = NowMs();
    Stmt s(writer_, "INSERT INTO users(name, token_hash, admin, created_ms) VALUES(?, ?, ?, ?) RETURNING id");
    s.Bind(1, name).Bind(2, token_hash).Bind(3, admin ? 1 : 0).Bind(4, now);
    if (!s.Step()) throw StoreError("insert user");
    if (out != nullptr) *out = User{s.Int(0), name, admin, now};
    s.Reset();
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::SetUserToken(const std::string& name, const std::string& token_hash) {
  return Write([&] {
    Stmt s(writer_, "UPDATE users SET token_hash = ? WHERE name = ?");
    s.Bind(1, token_hash).Bind(2, name).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "no user '" + name + "'");
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::RemoveUser(const std::string& name) {
  return Write([&] {
    Stmt s(writer_, "DELETE FROM users WHERE name = ?");
    s.Bind(1, name).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "no user '" + name + "'");
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::FindUserByTokenHash(const std::string& token_hash, User* out) {
  return Read([&] {
    Stmt s(reader_, "SELECT id, name, admin, created_ms FROM users WHERE token_hash = ?");
    s.Bind(1, token_hash);
    if (!s.Step()) return ServiceStatus::Error(ErrorCode::kNotFound, "no user with that token");
    *out = User{s.Int(0), s.Text(1), s.Int(2) != 0, s.Int(3)};
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::ListUsers(std::vector<User>* out) {
  out->clear();
  return Read([&] {
    Stmt s(reader_, "SELECT id, name, admin, created_ms FROM users ORDER BY name");
    while (s.Step()) out->push_back(User{s.Int(0), s.Text(1), s.Int(2) != 0, s.Int(3)});
    return ServiceStatus::Ok();
  });
}

}  // namespace mudcrack::server
