// Tests for proto/convert/case_convert.cpp.
#include "case_convert.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "mudcrack/case_fields.h"

namespace mudcrack {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// Every field of CaseSpec set away from its default, row by row of the field table, each to a different
// value; the booleans all to `flags` (proto3 cannot tell false from unset, so both settings are tested).
CaseSpec EveryFieldSet(bool flags) {
  CaseSpec c;
  int k = 0;
  for (const CaseField& f : CaseFields()) {
    ++k;
    std::visit(
        [&](auto* v) {
          using T = std::remove_cvref_t<decltype(*v)>;
          if constexpr (std::is_same_v<T, double>) *v = 1.5 + 0.25 * k;
          else if constexpr (std::is_same_v<T, int32_t>) *v = k + 2;
          else if constexpr (std::is_same_v<T, int64_t>) *v = 123456789012 + k;
          else if constexpr (std::is_same_v<T, uint64_t>) *v = 18446744073709551557ull - k;
          else if constexpr (std::is_same_v<T, bool>) *v = flags;
          else if constexpr (std::is_same_v<T, std::string>) *v = "name-" + std::string(f.path);
          else if constexpr (std::is_same_v<T, CaseTable>) *v = {{1.0 * k, k + 1.5}, {2.0 * k + 1, 3.25}};
          else *v = {k + 0.5, k + 1.0, 0.1 * k};
        },
        FieldOf(c, f));
  }
  return c;
}

// The paths of the rows whose values differ between a and b.
std::vector<std::string> DifferingFields(const CaseSpec& a, const CaseSpec& b) {
  std::vector<std::string> out;
  for (const CaseField& f : CaseFields()) {
    const bool same = std::visit(
        [&](const auto* x) {
          using P = std::remove_reference_t<decltype(x)>;
          return *x == *std::get<P>(FieldOf(b, f));
        },
        FieldOf(a, f));
    if (!same) out.emplace_back(f.path);
  }
  return out;
}

// Appends the path of every leaf field of `m` that is unset (default, or an empty list).
void CollectUnset(const Message& m, const std::string& path, std::vector<std::string>* unset) {
  const Descriptor* d = m.GetDescriptor();
  const Reflection* r = m.GetReflection();
  for (int k = 0; k < d->field_count(); ++k) {
    const FieldDescriptor* f = d->field(k);
    const std::string p = path.empty() ? f->name() : path + "." + f->name();
    if (f->is_repeated()) {
      if (r->FieldSize(m, f) == 0) unset->push_back(p);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (!r->HasField(m, f)) unset->push_back(p);
      else CollectUnset(r->GetMessage(m, f), p, unset);
    } else if (!r->HasField(m, f)) {
      unset->push_back(p);
    }
  }
}

// Appends every leaf field path of message type `d` that is not a key of the JSON object `j`.
void CollectMissingKeys(const Descriptor* d, const nlohmann::json& j, const std::string& path,
                        std::vector<std::string>* missing) {
  for (int k = 0; k < d->field_count(); ++k) {
    const FieldDescriptor* f = d->field(k);
    const std::string p = path.empty() ? f->name() : path + "." + f->name();
    if (!j.contains(f->name())) {
      missing->push_back(p);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated()) {
      CollectMissingKeys(f->message_type(), j[f->name()], p, missing);
    }
  }
}

class CaseConvertTest : public ::testing::Test {
 protected:
  static std::string Diff(const v1::Case& a, const v1::Case& b) {
    google::protobuf::util::MessageDifferencer differ;
    std::string report;
    differ.ReportDifferencesToString(&report);
    differ.Compare(a, b);
    return report;
  }
};

TEST_F(CaseConvertTest, ToProtoSetsEveryFieldOfTheMessage) {
  v1::Case p;
  CaseToProto(EveryFieldSet(true), &p);
  std::vector<std::string> unset;
  CollectUnset(p, "", &unset);
  EXPECT_TRUE(unset.empty()) << "fields CaseToProto left at their default: " << testing::PrintToString(unset);
}

TEST_F(CaseConvertTest, ProtoRoundTripKeepsEveryFieldWithFlagsTrue) {
  CaseSpec back;
  v1::Case first, second;
  CaseToProto(EveryFieldSet(true), &first);
  CaseFromProto(first, &back);
  CaseToProto(back, &second);
  EXPECT_EQ(Diff(first, second), "");
  EXPECT_TRUE(DifferingFields(EveryFieldSet(true), back).empty());
  EXPECT_TRUE(back.output.png);
}

TEST_F(CaseConvertTest, ProtoRoundTripKeepsEveryFieldWithFlagsFalse) {
  const CaseSpec original = EveryFieldSet(false);
  v1::Case first;
  CaseToProto(original, &first);
  CaseSpec back;
  CaseFromProto(first, &back);
  v1::Case second;
  CaseToProto(back, &second);
  EXPECT_EQ(Diff(first, second), "");
  EXPECT_TRUE(DifferingFields(original, back).empty()) << testing::PrintToString(DifferingFields(original, back));
  EXPECT_FALSE(back.evaporation.enabled);
}

TEST_F(CaseConvertTest, DefaultsSurviveTheProtoRoundTrip) {
  v1::Case p;
  CaseToProto(CaseSpec{}, &p);
  CaseSpec back;
  CaseFromProto(p, &back);
  v1::Case again;
  CaseToProto(back, &again);
  EXPECT_EQ(Diff(p, again), "");
  EXPECT_TRUE(back.coupling.hydraulics);
  EXPECT_DOUBLE_EQ(back.hydraulics.n, CaseSpec{}.hydraulics.n);
  EXPECT_EQ(back.hydraulics.scheme, "explicit");
}

TEST_F(CaseConvertTest, JsonPrintsEveryFieldIncludingZerosAndFalse) {
  CaseSpec c;
  c.stop.end_w_pct = 0.0;
  c.coupling.hydraulics = false;
  const nlohmann::json j = nlohmann::json::parse(CaseToJson(c));
  std::vector<std::string> missing;
  CollectMissingKeys(v1::Case::descriptor(), j, "", &missing);
  EXPECT_TRUE(missing.empty()) << "fields CaseToJson did not print: " << testing::PrintToString(missing);
  EXPECT_EQ(j["coupling"]["hydraulics"], false);
  EXPECT_EQ(j["stop"]["end_w_pct"], 0);
  EXPECT_TRUE(j["output"]["snapshot_w_pct"].is_array());
}

TEST_F(CaseConvertTest, JsonUsesTheProtoFieldNames) {
  const nlohmann::json j = nlohmann::json::parse(CaseToJson(CaseSpec{}));
  EXPECT_TRUE(j["geometry"].contains("r_min_mm"));
  EXPECT_FALSE(j["geometry"].contains("rMinMm"));
}

TEST_F(CaseConvertTest, JsonRoundTripThroughResolveCaseKeepsEveryField) {
  CaseSpec original = EveryFieldSet(false);
  original.preset = "";  // a named preset would become the base; the fields themselves are under test
  CaseSpec back;
  const Status s = ResolveCase(CaseToJson(original), {}, &back);
  ASSERT_TRUE(s.ok()) << s.ToString();
  v1::Case a, b;
  CaseToProto(original, &a);
  CaseToProto(back, &b);
  EXPECT_EQ(Diff(a, b), "");
  EXPECT_TRUE(DifferingFields(original, back).empty()) << testing::PrintToString(DifferingFields(original, back));
}

TEST_F(CaseConvertTest, DoublesSurviveJsonBitForBit) {
  CaseSpec c;
  c.hydraulics.alpha = 0.1 + 0.2;  // 0.30000000000000004
  c.geometry.r_min_mm = 1.0 / 3.0;
  c.soil.shrinkage_coefficient = 5e-324;  // the smallest subnormal
  CaseSpec back;
  ASSERT_TRUE(ResolveCase(CaseToJson(c), {}, &back).ok());
  EXPECT_EQ(back.hydraulics.alpha, c.hydraulics.alpha);
  EXPECT_EQ(back.geometry.r_min_mm, c.geometry.r_min_mm);
  EXPECT_EQ(back.soil.shrinkage_coefficient, c.soil.shrinkage_coefficient);
}

}  // namespace
}  // namespace mudcrack
