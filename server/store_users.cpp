// MetadataStore: users — add, re-token, remove, find by token hash, list (contract in metadata_store.h).
#include "metadata_store.h"

#include "store_rows.h"

namespace mudcrack::server {

using sql::Internal;
using sql::Stmt;
using sql::StoreError;
using sql::WriteTxn;

ServiceStatus MetadataStore::AddUser(const std::string& name, const std::string& token_hash, bool admin, User* out) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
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
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::SetUserToken(const std::string& name, const std::string& token_hash) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    Stmt s(writer_, "UPDATE users SET token_hash = ? WHERE name = ?");
    s.Bind(1, token_hash).Bind(2, name).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "no user '" + name + "'");
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::RemoveUser(const std::string& name) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    Stmt s(writer_, "DELETE FROM users WHERE name = ?");
    s.Bind(1, name).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "no user '" + name + "'");
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::FindUserByTokenHash(const std::string& token_hash, User* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  try {
    Stmt s(reader_, "SELECT id, name, admin, created_ms FROM users WHERE token_hash = ?");
    s.Bind(1, token_hash);
    if (!s.Step()) return ServiceStatus::Error(ErrorCode::kNotFound, "no user with that token");
    *out = User{s.Int(0), s.Text(1), s.Int(2) != 0, s.Int(3)};
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::ListUsers(std::vector<User>* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  out->clear();
  try {
    Stmt s(reader_, "SELECT id, name, admin, created_ms FROM users ORDER BY name");
    while (s.Step()) out->push_back(User{s.Int(0), s.Text(1), s.Int(2) != 0, s.Int(3)});
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

}  // namespace mudcrack::server
