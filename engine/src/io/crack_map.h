// Crack maps: a picture of the sample like a photo from above (3D), drawn as the continuum each
// particle stands for (step/observables.h, "continuum view"): soil wherever a surface grain is seen or
// an intact bond joins two surface grains, coloured by the water content of that grain (wet: dark
// brown, dry: light tan); the crack colour only where the soil is open — across broken bonds, at the
// mould wall it left, or down to the bare base — so the pores between shrunken bonded grains stay soil.
// The map has its own top view with cells of at most 0.25 mm (finer than the CIF's when the grains are
// large), so a 1 mm crack spans four or more cells; under it a band with a scale bar and the mean water
// content and time. The CIF (step/crack_analysis.h) keeps its own raster and rule. 2D slices (x–z)
// are drawn from the side instead.
#ifndef MUDCRACK_IO_CRACK_MAP_H_
#define MUDCRACK_IO_CRACK_MAP_H_

#include <string>

#include "io/png_image.h"
#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"
#include "step/crack_analysis.h"

namespace mudcrack {

inline constexpr Rgb kCrackColour{24, 18, 16};        // cracks, gaps to the mould wall, the bare base
inline constexpr Rgb kMouldColour{60, 64, 76};        // the mould's outline (and its particles in 2D)
inline constexpr Rgb kBackgroundColour{236, 236, 236};
inline constexpr Rgb kLabelColour{30, 30, 30};        // the legend's scale bar and text
inline constexpr Rgb kWetSoilColour{104, 80, 58};     // w ≥ w0
inline constexpr Rgb kDrySoilColour{206, 184, 150};   // w ≤ shrinkage limit

// Draws the crack map of s into *image. Pixels are square cells of the map's top view (scaled up by a
// whole factor for small samples), the legend band below; north is +y. The analyzer gives the options
// (and, for 2D slices, the top line).
void RenderCrackMap(const Model& m, const State& s, CrackAnalyzer* analyzer, RgbImage* image);

// RenderCrackMap + WritePng.
Status WriteCrackMap(const std::string& path, const Model& m, const State& s, CrackAnalyzer* analyzer);

}  // namespace mudcrack

#endif  // MUDCRACK_IO_CRACK_MAP_H_
