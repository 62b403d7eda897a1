// The metadata store's sqlite3 layer: errors, statement execution and connections (see
// sqlite_wrapper.h).
#include "sqlite_wrapper.h"

namespace mudcrack::server::sql {

[[noreturn]] void Fail(sqlite3* db, const std::string& what) {
  throw StoreError(what + ": " + sqlite3_errmsg(db), sqlite3_errcode(db) & 0xff);
}

void Exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err != nullptr ? err : "unknown error";
    sqlite3_free(err);
    throw StoreError(std::string("sqlite: ") + msg, sqlite3_errcode(db) & 0xff);
  }
}

sqlite3* OpenConnection(const std::string& path, bool read_only) {
  sqlite3* db = nullptr;
  int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    std::string msg = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw StoreError("cannot open " + path + ": " + msg);
  }
  sqlite3_busy_timeout(db, 5000);
  Exec(db, "PRAGMA foreign_keys=ON; PRAGMA synchronous=NORMAL;");
  if (read_only) Exec(db, "PRAGMA query_only=ON;");
  return db;
}

ServiceStatus Internal(const std::exception& e) {
  const auto* se = dynamic_cast<const StoreError*>(&e);
  const int code = se != nullptr ? se->code : 0;
  if (code == SQLITE_FULL)
    return ServiceStatus::Error(ErrorCode::kResourceExhausted,
                                std::string("the server's disk is full; try again when space is freed (store: ") + e.what() + ")");
  if (code == SQLITE_IOERR || code == SQLITE_READONLY || code == SQLITE_CANTOPEN)
    return ServiceStatus::Error(ErrorCode::kUnavailable, std::string("the server cannot write its store (store: ") + e.what() + ")");
  return ServiceStatus::Error(ErrorCode::kInternal, std::string("store: ") + e.what());
}

}  // namespace mudcrack::server::sql
