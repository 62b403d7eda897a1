// A small RAII layer over sqlite3 for the metadata store: connections opened with the store's pragmas,
// prepared statements with chained binds, IMMEDIATE write transactions and snapshot read transactions.
// Failures throw StoreError; the store's methods catch it and return ServiceStatus (Internal).
// Not thread safe: one connection per thread at a time (the store holds a mutex per connection).
#ifndef MUDCRACK_SERVER_SQLITE_WRAPPER_H_
#define MUDCRACK_SERVER_SQLITE_WRAPPER_H_

#include <sqlite3.h>

#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>

#include "service_status.h"

namespace mudcrack::server::sql {

struct StoreError : std::runtime_error {
  explicit StoreError(const std::string& what, int sqlite_code = 0) : std::runtime_error(what), code(sqlite_code) {}
  int code;  // the SQLite result code (primary), 0 when not from SQLite
};

[[noreturn]] void Fail(sqlite3* db, const std::string& what);
// Runs one or more statements without results.
void Exec(sqlite3* db, const char* sql);
// Opens (creating) the file with foreign keys on, synchronous=NORMAL and a 5 s busy timeout;
// read_only makes the connection query-only.
sqlite3* OpenConnection(const std::string& path, bool read_only);
// A caught failure as the store reports it, "store: …": kResourceExhausted when the disk is full
// (SQLITE_FULL), kUnavailable when the file cannot be written (an I/O error, read-only), else kInternal.
ServiceStatus Internal(const std::exception& e);

// A prepared statement; Bind* are 1-based, column readers 0-based.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK) Fail(db, "prepare");
  }
  ~Stmt() { sqlite3_finalize(st_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& Bind(int k, int64_t v) { return Check(sqlite3_bind_int64(st_, k, v)); }
  Stmt& Bind(int k, int v) { return Bind(k, static_cast<int64_t>(v)); }
  Stmt& Bind(int k, double v) { return Check(sqlite3_bind_double(st_, k, v)); }
  Stmt& Bind(int k, const std::string& v) {
    return Check(sqlite3_bind_text(st_, k, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  Stmt& BindNull(int k) { return Check(sqlite3_bind_null(st_, k)); }

  // True while a row is available.
  bool Step() {
    int rc = sqlite3_step(st_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail(db_, "step");
  }
  void Run() {
    while (Step()) {
    }
  }
  void Reset() {
    sqlite3_reset(st_);
    sqlite3_clear_bindings(st_);
  }
  int64_t Int(int c) const { return sqlite3_column_int64(st_, c); }
  double Real(int c) const { return sqlite3_column_double(st_, c); }
  std::string Text(int c) const {
    const unsigned char* t = sqlite3_column_text(st_, c);
    return t != nullptr ? std::string(reinterpret_cast<const char*>(t), sqlite3_column_bytes(st_, c)) : std::string();
  }
  bool IsNull(int c) const { return sqlite3_column_type(st_, c) == SQLITE_NULL; }

 private:
  Stmt& Check(int rc) {
    if (rc != SQLITE_OK) Fail(db_, "bind");
    return *this;
  }
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
};

// BEGIN IMMEDIATE … COMMIT; rolls back when not committed.
class WriteTxn {
 public:
  explicit WriteTxn(sqlite3* db) : db_(db) { Exec(db_, "BEGIN IMMEDIATE"); }
  ~WriteTxn() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void Commit() {
    Exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

// A read transaction on the reader connection, so multi-statement reads see one snapshot.
class ReadTxn {
 public:
  explicit ReadTxn(sqlite3* db) : db_(db) { Exec(db_, "BEGIN"); }
  ~ReadTxn() { sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr); }

 private:
  sqlite3* db_;
};

}  // namespace mudcrack::server::sql

#endif  // MUDCRACK_SERVER_SQLITE_WRAPPER_H_
