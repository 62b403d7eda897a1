// Crack maps: a picture of the sample like a photo from above (3D) — soil coloured by the water
// content of the grain one sees (wet: dark brown, dry: light tan), lit by its relief, cracks and the
// exposed mould base in one dark crack colour, the mould's outline, a light background. 2D slices
// (x–z) are drawn from the side instead. Built from CrackAnalyzer's top view, so the pixels marked
// as cracks are exactly the cells that count in the crack intensity factor.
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
inline constexpr Rgb kWetSoilColour{104, 80, 58};     // w ≥ w0
inline constexpr Rgb kDrySoilColour{206, 184, 150};   // w ≤ shrinkage limit

// Draws the crack map of s into *image. Pixels are square cells of the analyzer's top view (scaled
// up by a whole factor for small samples); north is +y.
void RenderCrackMap(const Model& m, const State& s, CrackAnalyzer* analyzer, RgbImage* image);

// RenderCrackMap + WritePng.
Status WriteCrackMap(const std::string& path, const Model& m, const State& s, CrackAnalyzer* analyzer);

}  // namespace mudcrack

#endif  // MUDCRACK_IO_CRACK_MAP_H_
