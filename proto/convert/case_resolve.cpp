// Resolving a case: the preset (or CaseSpec defaults) as the base, the case's own fields merged on top
// at the JSON level (a present field wins even when 0 or false), then the "dotted.path=value"
// overrides, then protobuf JSON -> Case -> CaseSpec. Problems are collected, not stopped at; every
// problem that comes back is bounded and escaped (DisplayText), so a hostile value cannot make the
// error huge or forge lines, and malformed JSON names the field path where it broke.
#include <google/protobuf/util/json_util.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "case_convert.h"
#include "case_json_schema.h"
#include "display_text.h"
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

// The dotted path ("soil.w0_pct", "output.snapshot_w_pct[2]") of the value being read at byte `at` of
// a JSON text: a scan of its keys, strings and brackets up to there ("" at the top level).
std::string JsonPathAt(const std::string& text, size_t at) {
  struct Frame {
    bool object;
    std::string key;
    int index = 0;
  };
  std::vector<Frame> stack;
  std::string last_string;
  for (size_t i = 0; i < std::min(at, text.size()); ++i) {
    const char ch = text[i];
    if (ch == '"') {
      size_t end = i + 1;
      while (end < text.size() && text[end] != '"') end += text[end] == '\\' ? 2 : 1;
      last_string = text.substr(i + 1, std::min(end, text.size()) - i - 1);
      i = end;
    } else if (ch == '{' || ch == '[') {
      stack.push_back({ch == '{', "", 0});
    } else if ((ch == '}' || ch == ']') && !stack.empty()) {
      stack.pop_back();
    } else if (ch == ':' && !stack.empty() && stack.back().object) {
      stack.back().key = last_string;
    } else if (ch == ',' && !stack.empty()) {
      if (stack.back().object) stack.back().key.clear();
      else ++stack.back().index;
    }
  }
  std::string path;
  for (const Frame& f : stack) {
    if (f.object && !f.key.empty()) {
      if (!path.empty()) path.push_back('.');
      path.append(f.key);
    } else if (!f.object) {
      path.push_back('[');
      path.append(std::to_string(f.index));
      path.push_back(']');
    }
  }
  return path;
}

// Malformed JSON at an Infinity or NaN (which JSON does not have): names the field path where the
// parser stopped and says so.
void LocateParseError(const std::string& text, std::vector<FieldViolation>* problems) {
  try {
    const json parsed = json::parse(text);
    (void)parsed;
  } catch (const json::parse_error& e) {
    const size_t at = e.byte > 0 ? e.byte - 1 : 0;
    const std::string path = JsonPathAt(text, at);
    size_t k = std::min(at, text.size());
    while (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
    const char c = k < text.size() ? static_cast<char>(text[k] | 0x20) : '\0';  // lower case
    if (c != 'i' && c != 'n') return;  // other syntax errors keep their line and column only
    for (FieldViolation& v : *problems) {
      if (!v.field.empty()) continue;
      v.field = path;
      v.description.append(" (JSON has no Infinity or NaN: give a finite number)");
    }
  } catch (const json::exception&) {
  }
}

// Every problem escaped and bounded (a field path to 200 bytes, a description to 600), and st's
// message rebuilt from them.
Status Bounded(const Status& st, std::vector<FieldViolation>* problems) {
  if (st.ok()) return st;
  for (FieldViolation& v : *problems) {
    v.field = DisplayText(v.field, 200);
    v.description = DisplayText(v.description, 600);
  }
  const std::string text = problems->empty() ? DisplayText(st.message(), 1000) : FormatViolations(*problems);
  return st.code() == Status::Code::kNotFound ? Status::NotFound(text) : Status::InvalidArgument(text);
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
  if (!case_json::ParseText(json_text, &user, problems)) {
    LocateParseError(json_text, problems);
    return Bounded(Status::InvalidArgument(FormatViolations(*problems)), problems);
  }
  if (!user.is_object()) {
    case_json::CheckMessage(v1::Case::descriptor(), &user, "", problems);
    return Bounded(Status::InvalidArgument(FormatViolations(*problems)), problems);
  }
  case_json::CheckMessage(v1::Case::descriptor(), &user, "", problems);
  return Bounded(ResolveChecked(std::move(user), overrides, out, problems), problems);
}

Status ResolveCase(const std::string& json_text, const std::vector<std::string>& overrides, CaseSpec* out) {
  std::vector<FieldViolation> problems;
  return ResolveCase(json_text, overrides, out, &problems);
}

Status ResolvePreset(const std::string& preset, const std::vector<std::string>& overrides, CaseSpec* out,
                     std::vector<FieldViolation>* problems) {
  problems->clear();
  CaseSpec base;
  if (!LoadPreset(preset, &base, problems)) return Bounded(Status::NotFound(FormatViolations(*problems)), problems);
  return Bounded(Finish(base, true, json::object(), overrides, out, problems), problems);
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
    return Bounded(Status::InvalidArgument(FormatViolations(*problems)), problems);
  }
  json user;
  if (!case_json::ParseText(text, &user, problems))
    return Bounded(Status::InvalidArgument(FormatViolations(*problems)), problems);
  case_json::CheckMessage(v1::Case::descriptor(), &user, "", problems);
  return Bounded(ResolveChecked(std::move(user), overrides, out, problems), problems);
}

Status ResolveCaseProto(const v1::Case& p, const std::vector<std::string>& overrides, CaseSpec* out) {
  std::vector<FieldViolation> problems;
  return ResolveCaseProto(p, overrides, out, &problems);
}

}  // namespace mudcrack
