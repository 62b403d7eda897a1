// The case's field table: one row per leaf field of CaseSpec (mudcrack/case.h), in the order of the
// mudcrack.v1.Case message. A row names the field by its proto path, says where CaseSpec keeps it, its
// lab unit, the values a case may give it and what it means. Everything that must visit every case
// field reads this table instead of naming the fields itself:
//   - the Case message conversion, both directions (proto/convert/case_convert.cpp, by reflection),
//   - the JSON form of a case in summary.json (io/case_json.cpp),
//   - validation's per-field checks (case_validation.cpp; the rules that relate fields stay there),
//   - the case-file reference, docs/case-file.md (`mudcrack case-reference` prints it).
// tests/proto/case_fields_test.cpp checks that the table and the proto name the same fields with the
// same types. docs/adding-a-case-field.md walks through adding one.
#ifndef MUDCRACK_CASE_FIELDS_H_
#define MUDCRACK_CASE_FIELDS_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "mudcrack/case.h"

namespace mudcrack {

// Where a row's value lives in a CaseSpec: a pointer of the field's C++ type.
using FieldRef = std::variant<double*, int32_t*, int64_t*, uint64_t*, bool*, std::string*, CaseTable*,
                              std::vector<double>*>;

// An interval of allowed numbers, each end open or closed. Every comparison fails for NaN.
struct Interval {
  double lo = 0.0, hi = 0.0;
  bool lo_open = false, hi_open = false;
  bool Contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  std::string ToString() const;  // "(0, 10000]"
};
inline Interval Closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Interval Positive(double hi) { return {0.0, hi, true, false}; }  // (0, hi]
inline Interval OpenBelow(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
inline Interval OpenAbove(double lo, double hi) { return {lo, hi, false, true}; }  // [lo, hi)
inline Interval Open(double lo, double hi) { return {lo, hi, true, true}; }        // (lo, hi)

struct CaseField {
  std::string_view path;          // proto field path, e.g. "hydraulics.n"
  FieldRef (*ref)(CaseSpec&);     // where CaseSpec keeps it
  std::string_view unit;          // the lab unit in messages and the reference ("mm", "%"; "" when none)
  std::string_view hint;          // said after the allowed range in a message ("0: off")
  // Numbers, list entries and table y values must lie in `range` (integers are checked as integers);
  // `range_for`, when set, gives the range for this case instead (a mould's unused sizes may be 0).
  Interval range;
  Interval (*range_for)(const CaseSpec&) = nullptr;
  // Tables: allowed x and its unit; `required` says whether the case must give at least one point.
  Interval x_range;
  std::string_view x_unit;
  bool (*required)(const CaseSpec&) = nullptr;
  // Text: the allowed names (nullptr: any text) and how a message introduces them ("one of").
  std::vector<std::string> (*names)() = nullptr;
  std::string_view names_intro = "one of";
  bool empty_allowed = false;     // text: "" is allowed besides the names
  bool checked = true;            // false: any value is accepted (seed, flags)
  std::string_view description;   // what it means, for the reference
};

// What a message or the reference says after a row's range: its unit and hint ("h (0: off)").
std::string UnitAndHint(const CaseField& f);

// Every case field, in proto order.
const std::vector<CaseField>& CaseFields();
// The row with this path, or nullptr.
const CaseField* FindCaseField(std::string_view path);

// The value a row names in a case, as a pointer of its type (std::get<double*>(...)), or to const.
using ConstFieldRef = std::variant<const double*, const int32_t*, const int64_t*, const uint64_t*, const bool*,
                                   const std::string*, const CaseTable*, const std::vector<double>*>;
inline FieldRef FieldOf(CaseSpec& c, const CaseField& f) { return f.ref(c); }
ConstFieldRef FieldOf(const CaseSpec& c, const CaseField& f);

// The case-file reference (docs/case-file.md), generated from the table: one section per message,
// one line per field with its unit, allowed values, the default (a CaseSpec{}'s value) and meaning.
std::string CaseReferenceMarkdown();

}  // namespace mudcrack

#endif  // MUDCRACK_CASE_FIELDS_H_
