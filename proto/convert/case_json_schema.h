// Checking case JSON against the mudcrack.v1.Case schema before protobuf sees it: parse text with
// line/column errors, report every unknown field, wrong type and non-finite or out-of-range number by
// its JSON path, rewrite accepted values to one canonical form, and apply "dotted.path=value" overrides.
// Private to mudcrack_proto_convert (case_resolve.cpp uses it).
#ifndef MUDCRACK_PROTO_CONVERT_CASE_JSON_SCHEMA_H_
#define MUDCRACK_PROTO_CONVERT_CASE_JSON_SCHEMA_H_

#include <google/protobuf/descriptor.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mudcrack/case.h"

namespace mudcrack::case_json {

// Case files larger than this are refused rather than parsed [bytes].
inline constexpr size_t kMaxTextBytes = 16u << 20;
// Deeper nesting than this is refused before parsing (a case is 3 levels deep).
inline constexpr int kMaxDepth = 64;

// Parses JSON text into *out. On failure appends one violation with an empty field whose description
// gives the line and column, and returns false.
bool ParseText(const std::string& text, nlohmann::json* out, std::vector<FieldViolation>* problems);

// Checks the object *value against message type `d` (path: the JSON path of *value, "" at the top).
// Every problem is appended; accepted values are rewritten in place: keys become the proto field
// names (lowerCamelCase JSON names are accepted), 64-bit integers given as strings become numbers,
// integral floats given for integer fields become integers. Returns true when nothing was appended.
bool CheckMessage(const google::protobuf::Descriptor* d, nlohmann::json* value, const std::string& path,
                  std::vector<FieldViolation>* problems);

// Applies one "dotted.path=value" override to the complete case JSON *doc (of type `d`). The path
// uses field names (e.g. "hydraulics.n"), may end in an index into a list ("bond.softening_um.y[2]"),
// and the value is typed by the field: text for strings (JSON quotes optional), a JSON number, true
// or false, a list as "[1, 2]" or "1,2", an object for a message (merged into the current one).
// Returns false (appending the problem) when the path or value is not allowed.
bool ApplyOverride(const google::protobuf::Descriptor* d, const std::string& override_text, nlohmann::json* doc,
                   std::vector<FieldViolation>* problems);

// "a, b, c": the field names of message `d`, for "allowed here" messages.
std::string FieldNames(const google::protobuf::Descriptor* d);

}  // namespace mudcrack::case_json

#endif  // MUDCRACK_PROTO_CONVERT_CASE_JSON_SCHEMA_H_
