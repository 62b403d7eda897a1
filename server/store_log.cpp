// MetadataStore: a job's log — append a line, read them in order (contract in metadata_store.h).
#include "metadata_store.h"

#include "store_rows.h"

namespace mudcrack::server {

using sql::InsertLog;
using sql::Stmt;

ServiceStatus MetadataStore::AppendLog(int64_t id, const std::string& kind, const std::string& message) {
  return Write([&] {
    InsertLog(writer_, id, kind, message);
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::Log(int64_t id, std::vector<LogEntry>* out) {
  out->clear();
  return Read([&] {
    Stmt s(reader_, "SELECT time_ms, kind, message FROM job_log WHERE job_id = ? ORDER BY id");
    s.Bind(1, id);
    while (s.Step()) out->push_back(LogEntry{s.Int(0), s.Text(1), s.Text(2)});
    return ServiceStatus::Ok();
  });
}

}  // namespace mudcrack::server
