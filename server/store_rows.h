// The metadata store's row helpers, shared by its files: the jobs table's column list and the
// JobRecord it reads into, a log line's insert, and the REAL-column guard against NaN.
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
void InsertLog(sqlite3* db, int64_t id, const std::string& kind, const std::string& message);
// SQLite REAL columns cannot hold NaN (it reads back as NULL); store non-finite values as 0.
double Finite(double v);

}  // namespace mudcrack::server::sql

#endif  // MUDCRACK_SERVER_STORE_ROWS_H_
