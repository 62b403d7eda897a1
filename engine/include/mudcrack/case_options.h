// The named options a case chooses among, as the enums the Model holds, each with its one list of names.
// A case names an option in text ("circular"); validation lists the names a field allows from these
// lists, and ModelParamsFromCase turns the text into the enum once, so no stage compares a string.
// Options that a registry provides (scenes, laws, relaxation methods) are looked up there instead.
#ifndef MUDCRACK_CASE_OPTIONS_H_
#define MUDCRACK_CASE_OPTIONS_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mudcrack {

template <class E>
struct OptionName {
  E value;
  std::string_view name;
};

enum class Mould : uint8_t { kRectangular, kCircular };
inline constexpr OptionName<Mould> kMouldNames[] = {{Mould::kRectangular, "rectangular"},
                                                    {Mould::kCircular, "circular"}};

// Time integration of the water balance (step/hydraulics.h).
enum class HydraulicScheme : uint8_t { kExplicit, kImplicit };
inline constexpr OptionName<HydraulicScheme> kHydraulicSchemeNames[] = {{HydraulicScheme::kExplicit, "explicit"},
                                                                        {HydraulicScheme::kImplicit, "implicit"}};

// The speed-knob bundle a case runs at (FidelityKnobsOf, mudcrack/case.h).
enum class Fidelity : uint8_t { kQuick, kDefault, kReference };
inline constexpr OptionName<Fidelity> kFidelityNames[] = {
    {Fidelity::kQuick, "quick"}, {Fidelity::kDefault, "default"}, {Fidelity::kReference, "reference"}};

// The unit a case gives van Genuchten's α in.
enum class AlphaUnit : uint8_t { kPerMetre, kPerKilopascal, kPerCentimetre };
inline constexpr OptionName<AlphaUnit> kAlphaUnitNames[] = {
    {AlphaUnit::kPerMetre, "1/m"}, {AlphaUnit::kPerKilopascal, "1/kPa"}, {AlphaUnit::kPerCentimetre, "1/cm"}};

// The option called `name`, into *out; false (and *out untouched) when the list has no such name.
template <class E, size_t N>
bool ParseOption(const OptionName<E> (&names)[N], std::string_view name, E* out) {
  for (const OptionName<E>& o : names) {
    if (o.name == name) {
      *out = o.value;
      return true;
    }
  }
  return false;
}

// The option's name ("" for a value missing from the list, which cannot happen for a listed enum).
template <class E, size_t N>
std::string_view OptionNameOf(const OptionName<E> (&names)[N], E value) {
  for (const OptionName<E>& o : names)
    if (o.value == value) return o.name;
  return "";
}

// Every name of a list, in order, for "must be one of ..." messages.
template <class E, size_t N>
std::vector<std::string> OptionNames(const OptionName<E> (&names)[N]) {
  std::vector<std::string> out;
  for (const OptionName<E>& o : names) out.emplace_back(o.name);
  return out;
}

}  // namespace mudcrack

#endif  // MUDCRACK_CASE_OPTIONS_H_
