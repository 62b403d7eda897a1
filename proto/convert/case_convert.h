// Case message <-> engine CaseSpec, and case files: protobuf JSON, presets as a base, field overrides.
// Linked by the daemon and the CLI; the engine never sees generated proto code.
#ifndef MUDCRACK_PROTO_CONVERT_CASE_CONVERT_H_
#define MUDCRACK_PROTO_CONVERT_CASE_CONVERT_H_

#include <string>
#include <vector>

#include "mudcrack/case.h"
#include "mudcrack/status.h"
#include "mudcrack/v1/case.pb.h"

namespace mudcrack {

void CaseToProto(const CaseSpec& c, v1::Case* out);
void CaseFromProto(const v1::Case& p, CaseSpec* out);

// The case as protobuf JSON with every field printed (a complete, editable case file).
std::string CaseToJson(const CaseSpec& c);

// Resolves a case: start from the preset named in json's "preset" (or from CaseSpec defaults when
// none), apply the JSON's fields on top (a field present in the JSON wins, even when 0 or false), then
// each "dotted.path=value" override. Errors name the JSON field path and what is allowed.
Status ResolveCase(const std::string& json, const std::vector<std::string>& overrides, CaseSpec* out);
// Same, from a preset name instead of JSON text.
Status ResolvePreset(const std::string& preset, const std::vector<std::string>& overrides, CaseSpec* out);
// Same, from a Case message (the service's Submit): preset, then the message's set fields, then overrides.
// A proto3 scalar without `optional` counts as set when it differs from its default (0, false, ""), so
// such a field cannot set a preset's value back to 0; a JSON case file can.
Status ResolveCaseProto(const v1::Case& p, const std::vector<std::string>& overrides, CaseSpec* out);

// The same three, also handing back each problem as a FieldViolation (JSON path "" for the case text as
// a whole: malformed JSON, a malformed override). The Status message has one "path: description" line
// per problem. A case that resolves is not validated: the caller runs ValidateCase (Simulation::Create
// does too). A case that does not resolve is validated as far as it could be read (a bad field keeps
// the base's value), and those problems are listed as well, so one pass reports every problem.
Status ResolveCase(const std::string& json, const std::vector<std::string>& overrides, CaseSpec* out,
                   std::vector<FieldViolation>* problems);
Status ResolvePreset(const std::string& preset, const std::vector<std::string>& overrides, CaseSpec* out,
                     std::vector<FieldViolation>* problems);
Status ResolveCaseProto(const v1::Case& p, const std::vector<std::string>& overrides, CaseSpec* out,
                        std::vector<FieldViolation>* problems);

// "path: description" lines, one per violation (just the description where the path is empty).
std::string FormatViolations(const std::vector<FieldViolation>& problems);

}  // namespace mudcrack

#endif  // MUDCRACK_PROTO_CONVERT_CASE_CONVERT_H_
