// Sample generation: dense random packings of spheres (3D) or discs (2D, x–z plane, y ≡ 0) in a
// rectangular box or a circular mould, with a layer of fixed boundary particles for the mould's base
// and walls, and the bond pairs of a packing.
//
// Contract
// - Units: SI (m). The mould interior is x ∈ [0, length], y ∈ [0, width], z ∈ [0, height] for a box;
//   a circular mould of diameter d has its axis at (d/2, d/2) and interior bounding box [0, d]² × [0, H].
//   2D packings live in the x–z plane: y = 0 for every particle, `width` is ignored.
// - Radii are drawn uniformly in [r_min, r_max] and never rescaled: every returned radius lies in that
//   range.
// - Numbering: soil particles (centre inside the interior) first, then boundary particles (centre in the
//   base or wall layer). This is Model's numbering contract. Within each group the order follows a
//   Morton curve through space (SortSpatially), for cache locality.
// - Reproducible: the same spec (seed included) gives bit-identical output for any thread count.
// - Method (see packing.cpp's design note): uniform random seeding at half size in a box taller than the
//   target, frictionless DEM inflation to full size, frictionless settling under a pseudo-gravity into a
//   jammed state, then classification into soil / boundary and trimming of everything above `height`.
//   The mean overlap of the final packing is ~1e-3 r; bonds made from it start stress-free (gap0).
// - Cost: O(N) per DEM step, ~10^4 steps; ~100k particles take about a minute on one core.
#ifndef MUDCRACK_SAMPLE_PACKING_H_
#define MUDCRACK_SAMPLE_PACKING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/status.h"
#include "mudcrack/vec3.h"

namespace mudcrack {

enum class MouldShape : uint8_t { kBox = 0, kCylinder = 1 };

struct PackingSpec {
  MouldShape shape = MouldShape::kBox;
  int dimension = 3;            // 3: spheres; 2: discs in the x–z plane
  double length = 0.0;          // box interior along x [m]
  double width = 0.0;           // box interior along y [m] (3D only)
  double height = 0.0;          // interior (soil layer) height along z [m]
  double diameter = 0.0;        // cylinder interior diameter [m] (3D; in 2D a slice of length = diameter)
  double r_min = 0.0;           // smallest radius [m]
  double r_max = 0.0;           // largest radius [m]
  // Thickness of the fixed particle layer outside the interior, in particle DIAMETERS 2·r_max (1 gives one
  // dense particle layer; 0: no boundary particles). Applied to the base (z < 0) when `base`, and to the
  // side walls when `walls`; side walls reach up to `height`.
  double boundary_layers = 1.0;
  bool base = true;
  bool walls = true;
  uint64_t seed = 1;
  int threads = 0;              // OpenMP threads for the generation DEM (0: runtime default)
};

struct Packing {
  int dimension = 3;
  std::vector<Vec3> position;     // centres [m] (n)
  std::vector<double> radius;     // radii [m] (n)
  std::vector<uint8_t> boundary;  // 1: boundary (mould) particle, 0: soil (n); soil come first
  int32_t n_soil = 0;
  Vec3 box_lo{0, 0, 0}, box_hi{0, 0, 0};  // bounding box of the interior [m]
  double solid_fraction = 0.0;    // soil solid volume (area in 2D) / interior volume [-]
  int64_t dem_steps = 0;          // generation DEM steps used
  int32_t size() const { return static_cast<int32_t>(radius.size()); }
};

// Generates the packing described by `spec`. InvalidArgument (naming the field) on a bad spec.
Status GeneratePacking(const PackingSpec& spec, Packing* out);

// Like GeneratePacking, but first looks for a cached copy keyed by every field of `spec` (threads
// excluded) in $MUDCRACK_CACHE_DIR (default ~/.cache/mudcrack/packings) and stores new ones there.
// Set MUDCRACK_CACHE_DIR=off to disable. Cache I/O failures fall back to generating (never an error).
Status GenerateOrLoadPacking(const PackingSpec& spec, Packing* out);

struct BondPairs {
  std::vector<int32_t> i, j;      // pairs with i < j (n_pairs); soil–boundary pairs have the soil one first
  std::vector<BondType> type;     // kSoilSoil or kSoilBoundary (n_pairs)
};

// All pairs whose surface gap |x_j − x_i| − r_i − r_j is below tolerance × (r_i + r_j)/2, excluding pairs
// of two boundary particles. Particles [0, n_soil) are soil, the rest boundary. Pairs are sorted by
// (i, j). O(N) with a cell grid. In 2D (dimension 2) only x and z are used.
void FindBondPairs(const std::vector<Vec3>& position, const std::vector<double>& radius, int32_t n_soil,
                   double tolerance, BondPairs* out);
inline void FindBondPairs(const Packing& p, double tolerance, BondPairs* out) {
  FindBondPairs(p.position, p.radius, p.n_soil, tolerance, out);
}

// Reorders the particles along a Morton (Z-order) curve of cells of size 2 r_max, soil and boundary
// groups separately (soil stays first), so that particles close in space are close in memory: the
// neighbour and bond loops then stay in cache. GeneratePacking returns packings already sorted.
void SortSpatially(Packing* p);

// Moves the particles flagged in `is_boundary` behind the others, keeping relative order within both
// groups, so soil particles come first; updates n_soil. `is_boundary` has one entry per particle.
void PartitionBoundaryLast(const std::vector<uint8_t>& is_boundary, Packing* p);

}  // namespace mudcrack

#endif  // MUDCRACK_SAMPLE_PACKING_H_
