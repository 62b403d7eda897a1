// The metadata store's row helpers, shared by its files: the jobs table's column list, the JobRecord it
// reads into and a job row's insert, a log line's insert, the synced-commit guard, and the REAL-column
// guard against NaN.
#ifndef MUDCRACK_SERVER_STORE_ROWS_H_
#define MUDCRACK_SERVER_STORE_ROWS_H_

#include <cstdint>
#include <string>

#include "job_types.h"
#include "sqlite_wrapper.h"

namespace mudcrack::server::sql {

// The columns ReadJob reads, in its order.
extern const char* const kJobColumns;
JobRecord ReadJob(const Stmt& s);
// Inserts `job` as a QUEUED row (its study fields included) with its "submitted" log line; sets its id,
// state and timestamps.
void InsertJobRow(sqlite3* db, JobRecord* job);
// While alive, the connection's commits are synced to disk (synchronous=FULL), then NORMAL again.
struct FullSync {
  explicit FullSync(sqlite3* db);
  ~FullSync();
  FullSync(const FullSync&) = delete;
  FullSync& operator=(const FullSync&) = delete;
  sqlite3* db;
};
void InsertLog(sqlite3* db, int64_t id, const std::string& kind, const std::string& message);
// SQLite REAL columns cannot hold NaN (it reads back as NULL); store non-finite values as 0.
double Finite(double v);

}  // namespace mudcrack::server::sql

#endif  // MUDCRACK_SERVER_STORE_ROWS_H_
