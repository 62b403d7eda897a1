// CaseReferenceMarkdown: the case-file reference page (docs/case-file.md), generated from the field
// table so that it names every field with the unit, allowed values and default the engine applies.
#include <string>
#include <type_traits>

#include "mudcrack/case_fields.h"
#include "util/text.h"

namespace mudcrack {
namespace {

std::string Numbers(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + FormatNumber(v[k]);
  return s + "]";
}

// The kind of value a field holds and its default, as the reference shows them.
struct Shown {
  enum class Kind { kScalar, kText, kTable, kList } kind;
  std::string type, value;
};

Shown Show(const CaseSpec& c, const CaseField& f) {
  return std::visit(
      [](const auto* v) -> Shown {
        using T = std::remove_cvref_t<decltype(*v)>;
        if constexpr (std::is_same_v<T, double>)
          return {Shown::Kind::kScalar, "number", FormatNumber(*v)};
        else if constexpr (std::is_same_v<T, int32_t> || std::is_same_v<T, int64_t> || std::is_same_v<T, uint64_t>)
          return {Shown::Kind::kScalar, "integer", std::to_string(*v)};
        else if constexpr (std::is_same_v<T, bool>)
          return {Shown::Kind::kScalar, "boolean", *v ? "true" : "false"};
        else if constexpr (std::is_same_v<T, std::string>)
          return {Shown::Kind::kText, "text", v->empty() ? "\"\"" : "`" + *v + "`"};
        else if constexpr (std::is_same_v<T, CaseTable>)
          return {Shown::Kind::kTable, "table {x, y}", v->x.empty() ? "(none)" : "x " + Numbers(v->x) + ", y " + Numbers(v->y)};
        else
          return {Shown::Kind::kList, "list of numbers", Numbers(*v)};
      },
      FieldOf(c, f));
}

std::string Allowed(const CaseField& f, const Shown& shown) {
  if (!f.checked) return "any";
  if (shown.kind == Shown::Kind::kText) {
    if (f.names == nullptr) return "any text";
    return std::string(f.empty_allowed ? "empty, or " : "") + QuotedList(f.names(), "`");
  }
  const std::string unit = UnitAndHint(f);
  const std::string range = (f.range_for ? "within " : "") + f.range.ToString() + (unit.empty() ? "" : " " + unit);
  if (shown.kind == Shown::Kind::kTable)
    return "x strictly increasing in " + f.x_range.ToString() + " " + std::string(f.x_unit) + "; y in " + range;
  if (shown.kind == Shown::Kind::kList) return "each in " + range;
  return range;
}

}  // namespace

std::string CaseReferenceMarkdown() {
  std::string out =
      "# The case file\n\n"
      "A case is every parameter of one run, in the lab's units. A case file is the protobuf JSON form of the\n"
      "`mudcrack.v1.Case` message (`proto/mudcrack/v1/case.proto`): `mudcrack preset NAME` prints a complete\n"
      "one, a file may name a `preset` and set only the fields it changes, and `--set path=value` overrides\n"
      "any field on the command line (`--set bond.softening_um.y[2]=40`, `--set output.snapshot_w_pct=100,60`).\n"
      "`mudcrack validate FILE` lists every problem with its field path and what is allowed.\n\n"
      "This page is generated from the field table (`engine/src/case_fields.cpp`) by `mudcrack case-reference`;\n"
      "a test fails when it is stale. *Default* is the value a case gets when neither it nor its preset sets the\n"
      "field; the presets set most fields (`mudcrack preset sr1`). Rules between fields (r_max ≥ r_min, a ramp\n"
      "under the step cap, the particle count a resolution implies, …) are checked too and listed in\n"
      "`engine/src/case_validation.cpp`. *within* marks a range that depends on another field (see its meaning).\n";
  const CaseSpec defaults;
  std::string section = "-";
  for (const CaseField& f : CaseFields()) {
    const size_t dot = f.path.find('.');
    const std::string here = dot == std::string_view::npos ? "" : std::string(f.path.substr(0, dot));
    if (here != section) {
      section = here;
      out += "\n## " + (section.empty() ? std::string("Top level") : "`" + section + "`") + "\n\n";
      out += "| field | type | allowed | default | meaning |\n|---|---|---|---|---|\n";
    }
    const Shown shown = Show(defaults, f);
    out += "| `" + std::string(f.path) + "` | " + shown.type + " | " + Allowed(f, shown) + " | " + shown.value + " | " +
           std::string(f.description) + " |\n";
  }
  return out;
}

}  // namespace mudcrack
