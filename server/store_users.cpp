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
    int64_t user_id = 0;
    {
      Stmt q(writer_, "SELECT id FROM users WHERE name = ?");
      q.Bind(1, name);
      if (!q.Step()) return ServiceStatus::Error(ErrorCode::kNotFound, "no user '" + name + "'");
      user_id = q.Int(0);
    }
    const std::string message = "cancelled: its owner was removed";
    std::vector<int64_t> queued;
    {
      Stmt q(writer_, "SELECT id FROM jobs WHERE owner = ? AND state = ?");
      q.Bind(1, name).Bind(2, static_cast<int>(JobState::kQueued));
      while (q.Step()) queued.push_back(q.Int(0));
    }
    const int64_t now = NowMs();
    for (int64_t id : queued) {
      Stmt c(writer_,
             "UPDATE jobs SET state = ?, end_ms = ?, update_ms = ?, error_code = ?, error_message = ?, cancel_requested = 1 "
             "WHERE id = ?");
      c.Bind(1, static_cast<int>(JobState::kCancelled)).Bind(2, now).Bind(3, now);
      c.Bind(4, static_cast<int>(ErrorCode::kCancelled)).Bind(5, message).Bind(6, id).Run();
      sql::InsertLog(writer_, id, "finished", message);
    }
    Stmt a(writer_, "UPDATE jobs SET owner = ? WHERE owner = ?");
    a.Bind(1, name + "~removed-" + std::to_string(user_id)).Bind(2, name).Run();
    Stmt b(writer_, "UPDATE studies SET owner = ? WHERE owner = ?");  // their studies go with their jobs
    b.Bind(1, name + "~removed-" + std::to_string(user_id)).Bind(2, name).Run();
    Stmt d(writer_, "DELETE FROM users WHERE id = ?");
    d.Bind(1, user_id).Run();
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
