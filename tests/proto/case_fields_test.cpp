// Tests for engine/src/case_fields.cpp against proto/mudcrack/v1/case.proto: the field table and the
// Case message name the same fields, in the same order, with the same types.
#include "mudcrack/case_fields.h"

#include <google/protobuf/descriptor.h>
#include <gtest/gtest.h>

#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "io/case_json.h"
#include "mudcrack/v1/case.pb.h"

namespace mudcrack {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;

// Every leaf of the Case message as "path:type", in declaration order; a Table is one leaf.
void CollectLeaves(const Descriptor* d, const std::string& prefix, std::vector<std::string>* out) {
  for (int k = 0; k < d->field_count(); ++k) {
    const FieldDescriptor* f = d->field(k);
    const std::string path = prefix.empty() ? f->name() : prefix + "." + f->name();
    if (f->message_type() == v1::Table::descriptor()) {
      out->push_back(path + ":table");
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      CollectLeaves(f->message_type(), path, out);
    } else {
      out->push_back(path + ":" + (f->is_repeated() ? "repeated " : "") + f->cpp_type_name());
    }
  }
}

// The same for the field table, from each row's C++ type.
std::vector<std::string> TableLeaves() {
  std::vector<std::string> out;
  CaseSpec c;
  for (const CaseField& f : CaseFields()) {
    const char* type = std::visit(
        [](auto* v) -> const char* {
          using T = std::remove_cvref_t<decltype(*v)>;
          if constexpr (std::is_same_v<T, double>) return "double";
          else if constexpr (std::is_same_v<T, int32_t>) return "int32";
          else if constexpr (std::is_same_v<T, int64_t>) return "int64";
          else if constexpr (std::is_same_v<T, uint64_t>) return "uint64";
          else if constexpr (std::is_same_v<T, bool>) return "bool";
          else if constexpr (std::is_same_v<T, std::string>) return "string";
          else if constexpr (std::is_same_v<T, CaseTable>) return "table";
          else return "repeated double";
        },
        FieldOf(c, f));
    out.push_back(std::string(f.path) + ":" + type);
  }
  return out;
}

TEST(CaseFieldsTest, TheTableNamesEveryFieldOfTheCaseMessageInOrderWithItsType) {
  std::vector<std::string> proto;
  CollectLeaves(v1::Case::descriptor(), "", &proto);
  EXPECT_EQ(TableLeaves(), proto);
}

TEST(CaseFieldsTest, EveryRowSaysWhatItMeans) {
  for (const CaseField& f : CaseFields()) EXPECT_FALSE(f.description.empty()) << f.path;
}

TEST(CaseFieldsTest, FindCaseFieldFindsARowByItsPathAndNothingElse) {
  ASSERT_NE(FindCaseField("hydraulics.n"), nullptr);
  EXPECT_EQ(FindCaseField("hydraulics.n")->path, "hydraulics.n");
  EXPECT_EQ(FindCaseField("hydraulics"), nullptr);
  EXPECT_EQ(FindCaseField("hydraulics.m"), nullptr);
}

TEST(CaseFieldsTest, ARowReadsAndWritesTheCaseSpecMemberItNames) {
  CaseSpec c;
  *std::get<double*>(FieldOf(c, *FindCaseField("hydraulics.n"))) = 1.75;
  *std::get<std::string*>(FieldOf(c, *FindCaseField("geometry.mould"))) = "circular";
  *std::get<int64_t*>(FieldOf(c, *FindCaseField("motion.relax_max_steps"))) = 77;
  EXPECT_EQ(c.hydraulics.n, 1.75);
  EXPECT_EQ(c.geometry.mould, "circular");
  EXPECT_EQ(c.motion.relax_max_steps, 77);
  const CaseSpec& read_only = c;
  EXPECT_EQ(*std::get<const double*>(FieldOf(read_only, *FindCaseField("hydraulics.n"))), 1.75);
}

TEST(CaseFieldsTest, TheSummaryJsonFormHasExactlyTheCaseMessagesKeys) {
  std::vector<std::string> proto;
  CollectLeaves(v1::Case::descriptor(), "", &proto);
  const nlohmann::ordered_json j = CaseToJsonObject(CaseSpec{});
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) {
    if (v.is_object() && !(v.contains("x") && v.contains("y"))) {
      for (const auto& [k2, v2] : v.items()) keys.push_back(k + "." + k2);
    } else {
      keys.push_back(k);
    }
  }
  ASSERT_EQ(keys.size(), proto.size());
  for (size_t i = 0; i < keys.size(); ++i) EXPECT_EQ(keys[i], proto[i].substr(0, proto[i].find(':')));
}

}  // namespace
}  // namespace mudcrack
