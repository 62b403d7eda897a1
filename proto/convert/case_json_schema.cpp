// Case JSON checked against the mudcrack.v1.Case descriptor, field by field, with every problem named
// by its JSON path; and "dotted.path=value" overrides typed by the field they set.
#include "case_json_schema.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

namespace mudcrack::case_json {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using nlohmann::json;

std::string Join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

// User text echoed in a message: control and non-ASCII bytes escaped, long text cut.
std::string Printable(const std::string& s, size_t max_chars = 60) {
  std::string out;
  for (size_t k = 0; k < s.size(); ++k) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const unsigned char ch = static_cast<unsigned char>(s[k]);
    if (ch < 0x20 || ch >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", ch);
      out += buf;
    } else {
      out += static_cast<char>(ch);
    }
  }
  return out;
}

std::string FormatNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// What a JSON value is, for "got ..." in a message.
std::string Describe(const json& v) {
  if (v.is_string()) return "the string \"" + Printable(v.get_ref<const std::string&>()) + "\"";
  if (v.is_number_float()) return FormatNumber(v.get<double>());
  if (v.is_number_unsigned()) return std::to_string(v.get<uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<int64_t>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_null()) return "null";
  if (v.is_array()) return "a list";
  if (v.is_object()) return "an object";
  return "an unreadable value";
}

void Add(std::vector<FieldViolation>* problems, const std::string& field, const std::string& description) {
  problems->push_back(FieldViolation{field, description});
}

const FieldDescriptor* FindField(const Descriptor* d, const std::string& key) {
  for (int k = 0; k < d->field_count(); ++k) {
    const FieldDescriptor* f = d->field(k);
    if (key == f->name() || key == f->json_name()) return f;
  }
  return nullptr;
}

bool IsIntegerType(const FieldDescriptor* f) {
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
    case FieldDescriptor::CPPTYPE_INT64:
    case FieldDescriptor::CPPTYPE_UINT32:
    case FieldDescriptor::CPPTYPE_UINT64: return true;
    default: return false;
  }
}

std::string ScalarKind(const FieldDescriptor* f) {
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT: return "number";
    case FieldDescriptor::CPPTYPE_BOOL: return "boolean (true or false)";
    case FieldDescriptor::CPPTYPE_STRING: return "string";
    case FieldDescriptor::CPPTYPE_MESSAGE: return "object";
    default: return IsIntegerType(f) ? "integer" : "value";
  }
}

// Integer bounds of a field type as (largest negative magnitude, largest positive value).
void IntegerBounds(const FieldDescriptor* f, uint64_t* neg_max, uint64_t* pos_max, const char** range) {
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
      *neg_max = uint64_t{1} << 31, *pos_max = (uint64_t{1} << 31) - 1, *range = "[-2147483648, 2147483647]";
      return;
    case FieldDescriptor::CPPTYPE_UINT32:
      *neg_max = 0, *pos_max = (uint64_t{1} << 32) - 1, *range = "[0, 4294967295]";
      return;
    case FieldDescriptor::CPPTYPE_INT64:
      *neg_max = uint64_t{1} << 63, *pos_max = (uint64_t{1} << 63) - 1,
      *range = "[-9223372036854775808, 9223372036854775807]";
      return;
    default:
      *neg_max = 0, *pos_max = std::numeric_limits<uint64_t>::max(), *range = "[0, 18446744073709551615]";
      return;
  }
}

// An integer JSON value (number, integral float or digit string) as sign and magnitude.
bool IntegerValue(const json& v, bool* negative, uint64_t* magnitude) {
  if (v.is_number_unsigned()) {
    *negative = false, *magnitude = v.get<uint64_t>();
    return true;
  }
  if (v.is_number_integer()) {
    const int64_t i = v.get<int64_t>();
    *negative = i < 0;
    *magnitude = *negative ? static_cast<uint64_t>(-(i + 1)) + 1 : static_cast<uint64_t>(i);
    return true;
  }
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (!std::isfinite(x) || std::floor(x) != x) return false;
    if (x >= 18446744073709551616.0 || x < -9223372036854775808.0) {
      // beyond 64 bits: report as out of range through the largest magnitude
      *negative = x < 0, *magnitude = std::numeric_limits<uint64_t>::max();
      return true;
    }
    *negative = x < 0;
    *magnitude = *negative ? static_cast<uint64_t>(-x) : static_cast<uint64_t>(x);
    return true;
  }
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    const char* begin = s.data();
    const char* end = s.data() + s.size();
    *negative = begin != end && *begin == '-';
    if (*negative) ++begin;
    if (begin == end) return false;
    auto [ptr, ec] = std::from_chars(begin, end, *magnitude);
    if (ec == std::errc::result_out_of_range) {
      *magnitude = std::numeric_limits<uint64_t>::max();
      return true;
    }
    return ec == std::errc() && ptr == end;
  }
  return false;
}

bool CheckScalar(const FieldDescriptor* f, json* v, const std::string& path, std::vector<FieldViolation>* problems) {
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT:
      if (!v->is_number()) {
        Add(problems, path, "expects a finite number (got " + Describe(*v) + ")");
        return false;
      }
      if (!std::isfinite(v->get<double>())) {
        Add(problems, path, "expects a finite number (got a number beyond the double range)");
        return false;
      }
      if (v->get<double>() == 0.0) *v = 0.0;  // -0 reads back as the integer 0: keep one zero
      return true;
    case FieldDescriptor::CPPTYPE_BOOL:
      if (!v->is_boolean()) {
        Add(problems, path, "expects true or false (got " + Describe(*v) + ")");
        return false;
      }
      return true;
    case FieldDescriptor::CPPTYPE_STRING:
      if (!v->is_string()) {
        Add(problems, path, "expects a string (got " + Describe(*v) + ")");
        return false;
      }
      return true;
    default:
      break;
  }
  if (!IsIntegerType(f)) {
    Add(problems, path, std::string("has an unsupported type ") + f->type_name());
    return false;
  }
  bool negative = false;
  uint64_t magnitude = 0;
  uint64_t neg_max = 0, pos_max = 0;
  const char* range = "";
  IntegerBounds(f, &neg_max, &pos_max, &range);
  if (!v->is_boolean() && IntegerValue(*v, &negative, &magnitude)) {
    if (negative ? magnitude > neg_max : magnitude > pos_max) {
      Add(problems, path, std::string("expects an integer in ") + range + " (got " + Describe(*v) + ")");
      return false;
    }
    if (negative && magnitude != 0)
      *v = static_cast<int64_t>(magnitude == (uint64_t{1} << 63) ? std::numeric_limits<int64_t>::min()
                                                                   : -static_cast<int64_t>(magnitude));
    else
      *v = magnitude;
    return true;
  }
  Add(problems, path, std::string("expects an integer in ") + range + " (got " + Describe(*v) + ")");
  return false;
}

bool CheckField(const FieldDescriptor* f, json* v, const std::string& path, std::vector<FieldViolation>* problems) {
  if (v->is_null()) {
    Add(problems, path, "null is not allowed (leave the field out to keep the preset's value)");
    return false;
  }
  if (f->is_repeated()) {
    if (!v->is_array()) {
      Add(problems, path, "expects a list of " + ScalarKind(f) + "s (got " + Describe(*v) + ")");
      return false;
    }
    bool ok = true;
    for (size_t k = 0; k < v->size(); ++k) {
      json& e = (*v)[k];
      std::string element_path = path;
      element_path.append("[").append(std::to_string(k)).append("]");
      if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE)
        ok = CheckMessage(f->message_type(), &e, element_path, problems) && ok;
      else
        ok = CheckScalar(f, &e, element_path, problems) && ok;
    }
    return ok;
  }
  if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) return CheckMessage(f->message_type(), v, path, problems);
  return CheckScalar(f, v, path, problems);
}

// Splits "name[3]" into name and index (index −1 when absent); false when malformed.
bool SplitIndex(const std::string& token, std::string* name, long long* index) {
  *index = -1;
  const size_t open = token.find('[');
  if (open == std::string::npos) {
    *name = token;
    return !token.empty() && token.find(']') == std::string::npos;
  }
  if (token.back() != ']' || open == 0) return false;
  *name = token.substr(0, open);
  const std::string digits = token.substr(open + 1, token.size() - open - 2);
  if (digits.empty()) return false;
  unsigned long long value = 0;
  auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || ptr != digits.data() + digits.size() || value > (1ull << 40)) return false;
  *index = static_cast<long long>(value);
  return true;
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// JSON text parsed quietly: nullopt-like (false) on any problem.
bool TryParse(const std::string& text, json* out) {
  std::vector<FieldViolation> ignored;
  return ParseText(text, out, &ignored);
}

// The override's value as JSON, shaped by the field it sets (element: one entry of a list).
json OverrideValue(const FieldDescriptor* f, bool element, const std::string& text) {
  json v;
  if (f->cpp_type() == FieldDescriptor::CPPTYPE_STRING && (element || !f->is_repeated())) {
    if (!text.empty() && text.front() == '"' && TryParse(text, &v) && v.is_string()) return v;
    return json(text);
  }
  if (f->is_repeated() && !element) {
    if (text.empty()) return json::array();
    if (TryParse(text, &v) && v.is_array()) return v;
    if (TryParse("[" + text + "]", &v)) return v;
    return json(text);
  }
  if (TryParse(text, &v)) return v;
  return json(text);
}

}  // namespace

std::string FieldNames(const Descriptor* d) {
  std::string names;
  for (int k = 0; k < d->field_count(); ++k) names += (k ? ", " : "") + d->field(k)->name();
  return names;
}

bool ParseText(const std::string& text, json* out, std::vector<FieldViolation>* problems) {
  if (text.size() > kMaxTextBytes) {
    Add(problems, "", "the case text is " + std::to_string(text.size()) + " bytes; at most " +
                          std::to_string(kMaxTextBytes) + " are accepted");
    return false;
  }
  // refuse deep nesting before the parser sees it
  int depth = 0, line = 1, column = 0;
  bool in_string = false, escaped = false;
  for (char ch : text) {
    ++column;
    if (ch == '\n') ++line, column = 0;
    if (in_string) {
      if (escaped) escaped = false;
      else if (ch == '\\') escaped = true;
      else if (ch == '"') in_string = false;
      continue;
    }
    if (ch == '"') in_string = true;
    else if (ch == '{' || ch == '[') {
      if (++depth > kMaxDepth) {
        Add(problems, "", "malformed case: nesting deeper than " + std::to_string(kMaxDepth) + " levels at line " +
                              std::to_string(line) + ", column " + std::to_string(column));
        return false;
      }
    } else if (ch == '}' || ch == ']') {
      --depth;
    }
  }
  try {
    *out = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e999
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) what = what.substr(bracket + 2);
    // a number overflow names the number but not where it is
    const size_t q1 = what.find('\''), q2 = what.rfind('\'');
    if (what.rfind("number overflow", 0) == 0 && q1 != std::string::npos && q2 > q1 + 1) {
      const size_t at = text.find(what.substr(q1 + 1, q2 - q1 - 1));
      if (at != std::string::npos) {
        const size_t line_start = text.rfind('\n', at);
        const size_t col = line_start == std::string::npos ? at + 1 : at - line_start;
        const long lines = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
        what = "at line " + std::to_string(lines) + ", column " + std::to_string(col) + ": " + what +
               " (beyond the double range)";
      }
    }
    Add(problems, "", "malformed JSON: " + Printable(what, 240));
    return false;
  }
  return true;
}

bool CheckMessage(const Descriptor* d, json* value, const std::string& path, std::vector<FieldViolation>* problems) {
  if (!value->is_object()) {
    Add(problems, path,
        std::string(path.empty() ? "the case must be a JSON object" : "expects an object") + " with the fields " +
            FieldNames(d) + " (got " + Describe(*value) + ")");
    return false;
  }
  bool ok = true;
  json accepted = json::object();
  for (auto& [key, v] : value->items()) {
    const FieldDescriptor* f = FindField(d, key);
    if (f == nullptr) {
      Add(problems, Join(path, Printable(key)), "unknown field; allowed here: " + FieldNames(d));
      ok = false;
      continue;
    }
    const std::string field_path = Join(path, f->name());
    if (accepted.contains(f->name())) {
      Add(problems, field_path, "is given twice (as \"" + f->name() + "\" and \"" + f->json_name() + "\")");
      ok = false;
      continue;
    }
    const bool field_ok = CheckField(f, &v, field_path, problems);
    // a message keeps its good fields; a bad scalar or list is left out (the base's value stays)
    if (field_ok || (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated() && v.is_object()))
      accepted[f->name()] = std::move(v);
    ok = ok && field_ok;
  }
  *value = std::move(accepted);
  return ok;
}

bool ApplyOverride(const Descriptor* d, const std::string& override_text, json* doc,
                   std::vector<FieldViolation>* problems) {
  const std::string shown = Printable(override_text, 120);
  const size_t eq = override_text.find('=');
  const std::string path_text = eq == std::string::npos ? "" : Trim(override_text.substr(0, eq));
  if (path_text.empty()) {
    Add(problems, "", "override '" + shown + "' must have the form dotted.path=value (e.g. hydraulics.n=1.3)");
    return false;
  }
  const std::string value_text = Trim(override_text.substr(eq + 1));
  const size_t first_problem = problems->size();
  auto fail = [&](const std::string& field, const std::string& description) {
    Add(problems, field, description);
    return false;
  };

  const Descriptor* message = d;
  json* node = doc;
  std::string path;
  size_t start = 0;
  while (true) {
    const size_t dot = path_text.find('.', start);
    const std::string token = path_text.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const bool last = dot == std::string::npos;
    std::string name;
    long long index = -1;
    if (!SplitIndex(token, &name, &index))
      return fail(Join(path, Printable(token)), "malformed path in override '" + shown +
                                                    "' (expected names separated by '.', e.g. bond.softening_um.y[2])");
    const FieldDescriptor* f = FindField(message, name);
    if (f == nullptr)
      return fail(Join(path, Printable(name)), "unknown field in override '" + shown + "'; allowed here: " +
                                                   FieldNames(message));
    path = Join(path, f->name());
    if (index >= 0 && !f->is_repeated())
      return fail(path, "is not a list, so it takes no index (override '" + shown + "')");
    if (index >= 0) path.append("[").append(std::to_string(index)).append("]");
    if (!node->is_object()) *node = json::object();

    if (!last) {
      if (f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE || f->is_repeated())
        return fail(path, "has no fields below it (override '" + shown + "')");
      json& child = (*node)[f->name()];
      if (!child.is_object()) child = json::object();
      node = &child;
      message = f->message_type();
      start = dot + 1;
      continue;
    }

    if (message == d && f->name() == "preset")
      return fail("preset", "cannot be overridden: name the preset in the case file's \"preset\" field or as the "
                            "case argument");
    json value = OverrideValue(f, index >= 0, value_text);
    const bool ok = index >= 0 ? CheckScalar(f, &value, path, problems) : CheckField(f, &value, path, problems);
    if (!ok) {
      for (size_t k = first_problem; k < problems->size(); ++k)
        (*problems)[k].description += " (override '" + shown + "')";
      return false;
    }
    json& slot = (*node)[f->name()];
    if (index >= 0) {
      const size_t size = slot.is_array() ? slot.size() : 0;
      if (static_cast<unsigned long long>(index) >= size)
        return fail(path, "index " + std::to_string(index) + " is out of range: the list has " + std::to_string(size) +
                              " entries (override '" + shown + "'; set the whole list to change its length)");
      slot[static_cast<size_t>(index)] = std::move(value);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated()) {
      if (!slot.is_object()) slot = json::object();
      slot.merge_patch(value);
    } else {
      slot = std::move(value);
    }
    return true;
  }
}

}  // namespace mudcrack::case_json
