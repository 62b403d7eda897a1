// The HTTP routes of studies (study_service.h), for dashboards and scripts: each needs `Authorization:
// Bearer <token>` and goes through StudyService, so visibility and refusals are those of the gRPC API
// (401 without a valid token, 404 for another user's study, 400 for a malformed id, 409 for cancelling a
// study whose children all ended). Bodies are the mudcrack.v1 messages as JSON (proto field names).
//   GET  /api/v1/studies[?all=1&page_size=N]   → {"studies": [...]}  (newest first, without children)
//   GET  /api/v1/studies/{id}                  → {"study": {... "children": [...]}}
//   GET  /api/v1/studies/{id}/results          → GetStudyResultsResponse: rows, stats, csv (a calibration: fit)
//   GET  /api/v1/studies/{id}/results.csv      → the table as text/csv (a download)
//   GET  /api/v1/studies/{id}/files/{name}     → a calibration's output: calibration.csv, calibration.json,
//                                                calibration_objective.svg, calibration_targets.svg
//   POST /api/v1/studies/{id}/cancel           → {"study": {...}}
#ifndef MUDCRACK_SERVER_HTTP_STUDY_ROUTES_H_
#define MUDCRACK_SERVER_HTTP_STUDY_ROUTES_H_

#include "job_service.h"
#include "study_service.h"

namespace httplib {
class Server;
}

namespace mudcrack::server {

void AddStudyRoutes(httplib::Server& s, JobService* service, StudyService* studies);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_HTTP_STUDY_ROUTES_H_
