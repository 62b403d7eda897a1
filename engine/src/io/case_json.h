// The CaseSpec as a JSON object with the proto's snake_case field names (which the case-file parser
// accepts), for summary.json. The CLI and the service can embed their own protobuf JSON instead.
#ifndef MUDCRACK_IO_CASE_JSON_H_
#define MUDCRACK_IO_CASE_JSON_H_

#include <nlohmann/json.hpp>

#include "mudcrack/case.h"

namespace mudcrack {

nlohmann::ordered_json CaseToJsonObject(const CaseSpec& c);

}  // namespace mudcrack

#endif  // MUDCRACK_IO_CASE_JSON_H_
