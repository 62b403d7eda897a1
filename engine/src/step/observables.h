// Observables the paper reports beyond the crack statistics of crack_analysis.h, one file each: the
// contact force network's fabric (force_fabric.cpp), the water content against depth
// (water_profile.cpp), the crack pattern of the top view (crack_pattern.cpp) and the void ratio
// (void_ratio.cpp). Each reads the Model and State (or a TopView) only; none changes the physics.
//
// Definitions, each a choice a researcher can check:
//  * force fabric: over the intact soil–soil bonds of a group with normal force of one sign (σn > 0
//    tension, σn < 0 compression), F_ab = Σ |f| n_a n_b / Σ |f|, f = F·n the bond's normal force and n
//    its unit normal (trace 1). Its in-plane part (x–y; 2D scenes x–z) has eigenvalues λ1 ≥ λ2:
//    anisotropy (λ1 − λ2)/(λ1 + λ2) (0: isotropic in the plane, 1: every force along one line) and
//    principal direction θ = ½ atan2(2F_xy, F_xx − F_yy), the angle of λ1's axis from +x towards +y
//    (2D: +z), in (−90°, 90°]. Groups: all bonds; bonds near a crack lip — the bond's midpoint lies,
//    in plan, within lip_distance (default 4 mean initial soil radii, two grain diameters; a square
//    window of ±⌈lip_distance / cell⌉ cells) of a cracked cell of the top view (a crack one sees from
//    above, the CIF's cells, the gap at a mould wall the soil left included); and the others (block
//    interiors). Closed micro-cracks do not make lips.
//  * depth profile: the soil particles binned by initial centre height z0, bins of equal height over
//    the range of the initial centres (the lowest centre opens bin 0, the highest closes the last),
//    solids-weighted mean w per bin (NaN for an empty bin); bin centres as heights above the initial
//    layer's base (the lowest z0 − r0).
//  * crack pattern, from the top view's cracked cells (the same cells as the CIF):
//    - soil cells: 4-connected components of the mould cells that are not cracked, of at least
//      min_cell_fraction of the mould area (smaller ones are crumbs); their areas.
//    - strip (a rectangular mould whose long side is ≥ 3× its short side; 2D scenes: the top line): a
//      crack crosses the strip when a cracked run of the centre line along the long axis (one that
//      does not touch the mould's ends: those are the gaps at the end walls) has a cracked run on both
//      quarter lines (¼ and ¾ of the width) within one width of it. Its position is the centre run's
//      midpoint along the long axis, its orientation the angle of the line through the quarter runs'
//      midpoints to the long axis (90°: straight across), its width the centre run's length × sin of
//      that angle. Spacing: distances between neighbouring cracks.
//    - mean crack width: 2 A / P, A the cracked area, P the length of the edges between cracked and
//      uncracked mould cells (a band of width w and length L ≫ w gives w).
//    - intersection angles: the cracked cells are thinned to a one-cell skeleton (Zhang–Suen);
//      junctions are skeleton cells with three or more skeleton branches (a cluster of touching ones is
//      one junction); each branch is followed for branch_cells cells (it counts when it runs at least
//      half of that), its direction is junction → where it ended, and the angles between angularly
//      neighbouring branches of a junction with 3 or more branches are the intersection angles (a T
//      gives 90°, 90°, 180°; a Y 120° three times; a cross 90° four times).
//  * void ratio: saturated Gs·w (the saturation line), particles Σ V_i / Σ Vs_i − 1 (the volumes the
//    shrinkage law gives the particles), sample (1 + e0) V / V0 − 1 with V = A·H the sample's measured
//    volume — A the plan area of the mould cells where soil is seen at the surface (not below the crack
//    depth), H the mean local-surface height over them above the mould base — V0 the same measure of
//    the initial packing, e0 = Σ V0_i / Σ Vs_i − 1.
//  * continuum view (continuum_view.cpp): a soil particle is at the surface when its top lies within
//    the crack depth of the local surface over its centre. Each soil–soil bond between two surface
//    particles covers the band between them (its bridge): the cells that project onto the plan segment
//    joining their centres within a half-width of it — intact: max(min(r_i, r_j), 0.55 L), L the pair's
//    plan distance (so the pore amid four bonded grains of a square is covered, and a bridge reaches no
//    further sideways than the grains' stamped discs); broken: 0.55 (r_i + r_j). The continuum's soil: mould cells where a surface grain is seen (the top view's owner,
//    not below the crack depth) or that an intact bond's bridge covers, and the closed pores left
//    between them; open (dark) only under a broken bond's bridge or in a gap of at least a grain's
//    footprint at the mould wall — where bonds broke or the layer left the wall.
//  * crack lines (crack_lines.cpp): what the paper calls a macro-crack, "soil–soil micro-cracks
//    concentrated along a line", as a photograph of the surface shows it. The cells under the bridges
//    of broken soil–soil bonds between two surface grains (open or still closed), in the mould, are
//    joined across gaps of up to one grain diameter (2 r_mean) and split into 8-connected lines; a
//    line's length is the largest extent of its cells along x, y and the two diagonals. A macro-crack
//    line is one at least as long as the initial layer is thick (kMacroLineThicknesses H): a crack in
//    a layer interacts with the layer over distances of about its thickness, and one longer than that
//    has outgrown the grain and flaw scale (SR1: 12.4 mm, half the strip's width; SC1: 5 mm). The
//    threshold is a choice: the time series gives the longest line, for any other.
#ifndef MUDCRACK_STEP_OBSERVABLES_H_
#define MUDCRACK_STEP_OBSERVABLES_H_

#include <array>
#include <cstdint>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "step/crack_analysis.h"

namespace mudcrack {

// --- force network (force_fabric.cpp) ---
struct ForceFabric {
  int64_t bonds = 0;                 // bonds of this sign [count]
  double fraction = 0.0;             // of the group's intact bonds [-]
  double mean_force = 0.0;           // mean |F·n| [N]
  std::array<double, 6> tensor{};    // F_xx, F_yy, F_zz, F_xy, F_xz, F_yz [-]
  double anisotropy = 0.0;           // in-plane (λ1 − λ2)/(λ1 + λ2) [-]
  double angle_deg = 0.0;            // in-plane direction of λ1 from +x, (−90, 90] [deg]
};
struct ForceGroup {
  int64_t intact = 0;  // intact soil–soil bonds of the group [count]
  ForceFabric tension, compression;
};
struct ForceNetwork {
  double lip_distance = 0.0;  // [m]
  ForceGroup all, lip, interior;
};
// 4 mean initial soil radii [m].
double DefaultLipDistance(const Model& m);
// The fabric of the intact soil–soil bonds, overall, near crack lips (of `view`, the state's top view)
// and in block interiors. When near_lip is given it is set per bond: 1 intact and near a lip, 0 intact
// elsewhere, 2 broken or not soil–soil.
void MeasureForceNetwork(const Model& m, const State& s, const TopView& view, double lip_distance, ForceNetwork* out,
                         std::vector<uint8_t>* near_lip = nullptr);
// The fabric of bonds with normals n[k] and signed normal forces f[k] (+ tension) [N] (the formula above).
void FabricOf(const std::vector<Vec3>& n, const std::vector<double>& f, bool two_d, ForceFabric* tension,
              ForceFabric* compression);

// --- water content against depth (water_profile.cpp) ---
struct DepthProfile {
  std::vector<double> z_mid;  // bin centres above the layer's initial base (lowest z0 − r0) [m]
  std::vector<double> w;      // solids-weighted mean w per bin [-] (NaN: empty)
  double thickness = 0.0;     // initial layer thickness, highest z0 + r0 − lowest z0 − r0 [m]
};
void MeasureDepthProfile(const Model& m, const State& s, int bins, DepthProfile* out);

// --- crack pattern (crack_pattern.cpp) ---
struct CrackPatternOptions {
  double min_cell_fraction = 0.002;  // a soil cell holds ≥ this fraction of the mould area [-]
  double strip_aspect = 3.0;         // a rectangular mould this elongated is a strip [-]
  double branch_radii = 6.0;         // junction branches are followed this far [mean radii]
};
struct StripCrack {
  double position = 0.0;   // along the long axis, from the mould's lower end [m]
  double angle_deg = 90.0; // to the long axis [deg], 90 straight across
  double width = 0.0;      // [m]
};
struct CrackPattern {
  bool strip = false;
  bool long_axis_y = false;           // strip: its long axis is y
  std::vector<StripCrack> cracks;     // strip: the cracks crossing it, by position
  std::vector<double> spacing;        // strip: between neighbouring cracks [m]
  std::vector<double> cell_area;      // soil cells, largest first [m²]
  double crack_area = 0.0;            // [m²] (2D: [m] of the top line)
  double crack_perimeter = 0.0;       // [m]
  double mean_width = 0.0;            // 2A/P [m]
  bool with_angles = false;           // the angles below were measured
  int64_t junctions = 0;              // junctions of 3 or more branches [count]
  std::vector<double> intersection_angles_deg;
};
// Everything above from the top view; the skeleton and its angles only when with_angles (they cost
// a few passes over the raster). branch_cells: the branch length in cells.
void MeasureCrackPattern(const TopView& v, const CrackPatternOptions& o, int branch_cells, bool with_angles,
                         CrackPattern* out);

// --- void ratio (void_ratio.cpp) ---
struct VoidRatio {
  double saturated = 0.0;   // Gs w [-]
  double particles = 0.0;   // Σ V_i / Σ Vs_i − 1 [-]
  double sample = 0.0;      // (1 + e0) V / V0 − 1 [-]
  double plan_area = 0.0;   // A [m²] (2D: [m²] per metre of slice)
  double thickness = 0.0;   // H [m]
};
// A and H of the view (soil seen at the surface, mean local surface over the mould base).
void MeasureSampleExtent(const Model& m, const TopView& v, double* plan_area, double* thickness);
// The void ratios; v is the current top view, initial_volume V0 = A·H of the initial packing [m³].
void MeasureVoidRatio(const Model& m, const State& s, const TopView& v, double initial_volume, VoidRatio* out);

// --- continuum view (continuum_view.cpp) ---
struct BondCover {
  std::vector<int32_t> intact_owner;  // per cell: the higher particle of an intact bridge over it, −1: none
  std::vector<uint8_t> broken;        // per cell: 1 when a broken bond's bridge covers it
};
void CoverBonds(const Model& m, const State& s, const TopView& v, BondCover* out);
// Per cell: the soil particle the continuum shows there, −1 where it is open (or outside the mould),
// kPoreCell for soil whose colour no grain in its row gives. Open: of the cells with no grain seen and
// no intact bridge, those under a broken bond's bridge, and every cell of such a region (8-connected)
// that touches the mould's edge with at least min_wall_gap_cells cells (the layer left the wall); the
// others are pores, soil.
inline constexpr int32_t kPoreCell = -2;
void ContinuumSoil(const TopView& v, const BondCover& cover, int64_t min_wall_gap_cells,
                   std::vector<int32_t>* soil_owner);
// A grain's footprint, (2 r_mean)² in cells of the view: the smallest wall gap that shows [cells].
int64_t GrainFootprintCells(const Model& m, const TopView& v);
// The view with `cracked` (and cracked_cells) replaced by the continuum's open cells (ContinuumSoil with
// a grain's footprint as the smallest wall gap); the continuum's soil owners in *soil_owner if given.
void ContinuumTopView(const Model& m, const State& s, const TopView& v, TopView* out,
                      std::vector<int32_t>* soil_owner = nullptr);
// The same from the state's bond cover (CoverBonds of v).
void ContinuumTopView(const Model& m, const TopView& v, const BondCover& cover, TopView* out,
                      std::vector<int32_t>* soil_owner = nullptr);
// A grain's diameter, 2 r_mean, in cells of the view (at least 1).
int GrainDiameterCells(const Model& m, const TopView& v);

// --- crack lines (crack_lines.cpp) ---
// A macro-crack line is at least this many initial layer thicknesses long (the definition above).
inline constexpr double kMacroLineThicknesses = 1.0;
struct CrackLines {
  int64_t lines = 0;     // lines at least min_length long [count]
  double longest = 0.0;  // the longest line [m] (0: no broken bond at the surface)
};
// The lines of cover.broken's cells in the mould, joined across gaps of up to join_cells cells (a
// square dilation by join_cells / 2), 8-connected; a line's length is the largest extent of its own
// cells along x, y and the two diagonals (within 8 % of its longest chord).
void MeasureCrackLines(const TopView& v, const BondCover& cover, int join_cells, double min_length, CrackLines* out);

// Of the top view's cracked cells (the CIF's), the shares under a broken and under an intact bond's bridge.
void ShareOfCrackedCells(const TopView& v, const BondCover& cover, double* across_broken, double* across_intact);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_OBSERVABLES_H_
