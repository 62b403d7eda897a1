// Case message <-> engine CaseSpec, row by row of the field table (mudcrack/case_fields.h) through
// protobuf reflection, and the complete protobuf JSON form of a case. case_convert_test round-trips
// every field.
#include "case_convert.h"

#include <google/protobuf/util/json_util.h>

#include <string_view>
#include <type_traits>

#include "mudcrack/case_fields.h"

namespace mudcrack {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// The message that holds a row's field and the field's descriptor: "hydraulics.n" is field n of the
// Hydraulics message in field hydraulics of the Case. The field table and the proto name the same
// fields with the same types (tests/proto/case_fields_test.cpp), so every lookup succeeds.
template <class M>
M* Holder(M* root, std::string_view path, const FieldDescriptor** field) {
  M* holder = root;
  const size_t dot = path.find('.');
  if (dot != std::string_view::npos) {
    const FieldDescriptor* section = root->GetDescriptor()->FindFieldByName(std::string(path.substr(0, dot)));
    if constexpr (std::is_const_v<M>)
      holder = &root->GetReflection()->GetMessage(*root, section);
    else
      holder = root->GetReflection()->MutableMessage(root, section);
    path.remove_prefix(dot + 1);
  }
  *field = holder->GetDescriptor()->FindFieldByName(std::string(path));
  return holder;
}

void SetRepeated(Message* m, const FieldDescriptor* f, const std::vector<double>& values) {
  for (double v : values) m->GetReflection()->AddDouble(m, f, v);
}

std::vector<double> GetRepeated(const Message& m, const FieldDescriptor* f) {
  const Reflection* r = m.GetReflection();
  std::vector<double> out(static_cast<size_t>(r->FieldSize(m, f)));
  for (size_t k = 0; k < out.size(); ++k) out[k] = r->GetRepeatedDouble(m, f, static_cast<int>(k));
  return out;
}

}  // namespace

void CaseToProto(const CaseSpec& c, v1::Case* out) {
  out->Clear();
  for (const CaseField& row : CaseFields()) {
    const FieldDescriptor* f = nullptr;
    Message* m = Holder<Message>(out, row.path, &f);
    const Reflection* r = m->GetReflection();
    std::visit(
        [&](const auto* v) {
          using T = std::remove_cvref_t<decltype(*v)>;
          if constexpr (std::is_same_v<T, double>)
            r->SetDouble(m, f, *v);
          else if constexpr (std::is_same_v<T, int32_t>)
            r->SetInt32(m, f, *v);
          else if constexpr (std::is_same_v<T, int64_t>)
            r->SetInt64(m, f, *v);
          else if constexpr (std::is_same_v<T, uint64_t>)
            r->SetUInt64(m, f, *v);
          else if constexpr (std::is_same_v<T, bool>)
            r->SetBool(m, f, *v);
          else if constexpr (std::is_same_v<T, std::string>)
            r->SetString(m, f, *v);
          else if constexpr (std::is_same_v<T, std::vector<double>>)
            SetRepeated(m, f, *v);
          else {  // a table: message Table {repeated double x, y}
            Message* t = r->MutableMessage(m, f);
            SetRepeated(t, t->GetDescriptor()->FindFieldByName("x"), v->x);
            SetRepeated(t, t->GetDescriptor()->FindFieldByName("y"), v->y);
          }
        },
        FieldOf(c, row));
  }
}

void CaseFromProto(const v1::Case& p, CaseSpec* out) {
  for (const CaseField& row : CaseFields()) {
    const FieldDescriptor* f = nullptr;
    const Message& m = *Holder<const Message>(&p, row.path, &f);
    const Reflection* r = m.GetReflection();
    std::visit(
        [&](auto* v) {
          using T = std::remove_cvref_t<decltype(*v)>;
          if constexpr (std::is_same_v<T, double>)
            *v = r->GetDouble(m, f);
          else if constexpr (std::is_same_v<T, int32_t>)
            *v = r->GetInt32(m, f);
          else if constexpr (std::is_same_v<T, int64_t>)
            *v = r->GetInt64(m, f);
          else if constexpr (std::is_same_v<T, uint64_t>)
            *v = r->GetUInt64(m, f);
          else if constexpr (std::is_same_v<T, bool>)
            *v = r->GetBool(m, f);
          else if constexpr (std::is_same_v<T, std::string>)
            *v = r->GetString(m, f);
          else if constexpr (std::is_same_v<T, std::vector<double>>)
            *v = GetRepeated(m, f);
          else {
            const Message& t = r->GetMessage(m, f);
            v->x = GetRepeated(t, t.GetDescriptor()->FindFieldByName("x"));
            v->y = GetRepeated(t, t.GetDescriptor()->FindFieldByName("y"));
          }
        },
        FieldOf(*out, row));
  }
}

std::string CaseToJson(const CaseSpec& c) {
  v1::Case p;
  CaseToProto(c, &p);
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string json;
  // printing a well-formed message cannot fail; a non-finite double prints as "NaN"/"Infinity"
  (void)google::protobuf::util::MessageToJsonString(p, &json, options);
  return json;
}

}  // namespace mudcrack
