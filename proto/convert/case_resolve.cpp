// Resolving a case: the preset (or CaseSpec defaults) as the base, the case's own fields merged on top
// at the JSON level (a present field wins even when 0 or false), then the "dotted.path=value"
// overrides, then protobuf JSON -> Case -> CaseSpec. Problems are collected, not stopped at.
#include <google/protobuf/util/json_util.h>

#include <nlohmann/json.hpp>

#include "case_convert.h"
#include "case_json_schema.h"
#include "mudcrack/scene.h"

namespace mudcrack {
namespace {

using nlohmann::json;

std::string PresetNames() {
  std::string names;
  for (const PresetInfo& p : Presets()) names += (names.empty() ? "" : ", ") + std::string(p.name);
  return names.empty() ? "(none registered)" : names;
}

// The named preset with its name recorded; a violation on "preset" when there is none.
bool LoadPreset(const std::string& name, CaseSpec* base, std::vector<FieldViolation>* problems) {
  CaseSpec c;
  const Status s = GetPreset(name, &c);
  if (!s.ok()) {
    problems->push_back({"preset", "unknown preset \"" + name + "\"; presets: " + PresetNames()});
    return false;
  }
  c.preset = name;
  *base = std::move(c);
  return true;
}

// True when `a` and `b` name the same field or one lies inside the other ("x" and "x.y", "x[2]").
bool Overlaps(const std::string& a, const std::string& b) {
  const std::string& shorter = a.size() <= b.size() ? a : b;
  const std::string& longer = a.size() <= b.size() ? b : a;
  if (shorter.empty() || longer.compare(0, shorter.size(), shorter) != 0) return false;
  return longer.size() == shorter.size() || longer[shorter.size()] == '.' || longer[shorter.size()] == '[';
}

// base (a complete case) ← user fields ← overrides, then into *out when nothing went wrong. When
// something did, and the base itself was found, the case as far as it could be read (bad fields
// keep the base's value) is validated too, so one pass reports every problem.
Status Finish(const CaseSpec& base, bool base_ok, const json& user, const std::vector<std::string>& overrides,
              CaseSpec* out, std::vector<FieldViolation>* problems) {
  const google::protobuf::Descriptor* d = v1::Case::descriptor();
  json merged = json::parse(CaseToJson(base));
  merged.merge_patch(user);
  for (const std::string& o : overrides) case_json::ApplyOverride(d, o, &merged, problems);

  v1::Case message;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const std::string text = merged.dump(-1, ' ', false, json::error_handler_t::replace);
  const auto parsed = google::protobuf::util::JsonStringToMessage(text, &message, options);
  if (!parsed.ok()) {
    // the schema check should have caught it; say what protobuf said rather than guess
    problems->push_back({"", "the case could not be read as mudcrack.v1.Case: " + parsed.ToString()});
    return Status::InvalidArgument(FormatViolations(*problems));
  }
  CaseSpec c;
  CaseFromProto(message, &c);
  if (!problems->empty()) {
    if (base_ok) {
      const std::vector<FieldViolation> read_problems = *problems;
      for (FieldViolation& v : ValidateCase(c)) {
        bool reported = false;
        for (const FieldViolation& r : read_problems) reported = reported || Overlaps(r.field, v.field);
        if (!reported) problems->push_back(std::move(v));
      }
    }
    return Status::InvalidArgument(FormatViolations(*problems));
  }
  *out = std::move(c);
  return Status::Ok();
}

// Checked user JSON (an object; bad fields already dropped and reported) → base from its "preset" → Finish.
Status ResolveChecked(json user, const std::vector<std::string>& overrides, CaseSpec* out,
                      std::vector<FieldViolation>* problems) {
  CaseSpec base;
  bool base_ok = true;
  if (user.contains("preset") && user["preset"].is_string()) {
    const std::string& name = user["preset"].get_ref<const std::string&>();
    if (!name.empty()) base_ok = LoadPreset(name, &base, problems);  // keeps collecting problems on the defaults
  }
  return Finish(base, base_ok, user, overrides, out, problems);
}

}  // namespace

std::string FormatViolations(const std::vector<FieldViolation>& problems) {
  std::string text;
  for (const FieldViolation& v : problems) {
    if (!text.empty()) text += '\n';
    text += v.field.empty() ? v.description : v.field + ": " + v.description;
  }
  return text;
}

Status ResolveCase(const std::string& json_text, const std::vector<std::string>& overrides, CaseSpec* out,
                   std::vector<FieldViolation>* problems) {
  problems->clear();
  json user;
  if (!case_json::ParseText(json_text, &user, problems)) return Status::InvalidArgument(FormatViolations(*problems));
  if (!user.is_object()) {
    case_json::CheckMessage(v1::Case::descriptor(), &user, "", problems);
    return Status::InvalidArgument(FormatViolations(*problems));
  }
  case_json::CheckMessage(v1::Case::descriptor(), &user, "", problems);
  return ResolveChecked(std::move(user), overrides, out, problems);
}

Status ResolveCase(const std::string& json_text, const std::vector<std::string>& overrides, CaseSpec* out) {
  std::vector<FieldViolation> problems;
  return ResolveCase(json_text, overrides, out, &problems);
}

Status ResolvePreset(const std::string& preset, const std::vector<std::string>& overrides, CaseSpec* out,
                     std::vector<FieldViolation>* problems) {
  problems->clear();
  CaseSpec base;
  if (!LoadPreset(preset, &base, problems)) return Status::NotFound(FormatViolations(*problems));
  return Finish(base, true, json::object(), overrides, out, problems);
}

Status ResolvePreset(const std::string& preset, const std::vector<std::string>& overrides, CaseSpec* out) {
  std::vector<FieldViolation> problems;
  return ResolvePreset(preset, overrides, out, &problems);
}

Status ResolveCaseProto(const v1::Case& p, const std::vector<std::string>& overrides, CaseSpec* out,
                        std::vector<FieldViolation>* problems) {
  problems->clear();
  // only the message's set fields are printed, so they alone go over the preset
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string text;
  const auto printed = google::protobuf::util::MessageToJsonString(p, &text, options);
  if (!printed.ok()) {
    problems->push_back({"", "the case message could not be printed as JSON: " + printed.ToString()});
    return Status::InvalidArgument(FormatViolations(*problems));
  }
  json user;
  if (!case_json::ParseText(text, &user, problems)) return Status::InvalidArgument(FormatViolations(*problems));
  case_json::CheckMessage(v1::Case::descriptor(), &user, "", problems);
  return ResolveChecked(std::move(user), overrides, out, problems);
}

Status ResolveCaseProto(const v1::Case& p, const std::vector<std::string>& overrides, CaseSpec* out) {
  std::vector<FieldViolation> problems;
  return ResolveCaseProto(p, overrides, out, &problems);
}

}  // namespace mudcrack
