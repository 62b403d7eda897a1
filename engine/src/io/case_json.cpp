// CaseToJsonObject: every CaseSpec field by its proto name, nested by section, from the field table.
#include "io/case_json.h"

#include <type_traits>

#include "mudcrack/case_fields.h"

namespace mudcrack {

nlohmann::ordered_json CaseToJsonObject(const CaseSpec& c) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const CaseField& f : CaseFields()) {
    const size_t dot = f.path.find('.');
    nlohmann::ordered_json& slot = dot == std::string_view::npos
                                       ? j[std::string(f.path)]
                                       : j[std::string(f.path.substr(0, dot))][std::string(f.path.substr(dot + 1))];
    std::visit(
        [&slot](const auto* v) {
          using T = std::remove_cvref_t<decltype(*v)>;
          if constexpr (std::is_same_v<T, CaseTable>)
            slot = {{"x", v->x}, {"y", v->y}};
          else
            slot = *v;
        },
        FieldOf(c, f));
  }
  return j;
}

}  // namespace mudcrack
