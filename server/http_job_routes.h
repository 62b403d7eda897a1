// The HTTP routes that the dashboard page needs beyond GET /api/v1/jobs[/{id}]: who the token belongs
// to, and for one job its time series from a row on (polling a running job), its events (bond breaks and
// log), its artefacts (listed and downloaded) and the two writes, cancel and resubmit. Each needs `Authorization: Bearer <token>` and goes
// through JobService, so visibility, quotas and refusals are those of the gRPC API: 401 for a missing or
// bad token, 404 for another user's job (its existence is not revealed) or a missing artefact, 400 naming
// the field for a malformed id, name or parameter, 409 for cancelling a finished job.
//   GET  /api/v1/whoami                                 → {"user", "admin"}
//   GET  /api/v1/jobs/{id}/series[?from=K&max_points=N]  → {"series": [...], "from", "total", "attempts", "state"}
//   GET  /api/v1/jobs/{id}/events[?max_breaks=N]        → {"breaks": [...], "breaks_total", "log": [...]}
//   GET  /api/v1/jobs/{id}/artefacts                    → {"artefacts": [{"name", "size_bytes", …}]}
//   GET  /api/v1/jobs/{id}/artefacts/{name}             → the file's bytes
//   POST /api/v1/jobs/{id}/cancel                       → {"job": {...}}
//   POST /api/v1/jobs/{id}/resubmit                     → {"job": {...}} (the caller's new job)
#ifndef MUDCRACK_SERVER_HTTP_JOB_ROUTES_H_
#define MUDCRACK_SERVER_HTTP_JOB_ROUTES_H_

#include "job_service.h"

namespace httplib {
class Server;
}

namespace mudcrack::server {

void AddJobRoutes(httplib::Server& s, JobService* service);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_HTTP_JOB_ROUTES_H_
