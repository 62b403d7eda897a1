// Helpers shared by the mechanical stages: thread count, water content of a particle or bond, the
// derived adjacency (MechanicsWork), contact-pair parameters and inertial (density-scaled) masses.
#ifndef MUDCRACK_STEP_MECHANICS_INIT_H_
#define MUDCRACK_STEP_MECHANICS_INIT_H_

#include <cstdint>
#include <limits>

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

// OpenMP threads for a mechanical loop over `work` items: the case's `threads` (0: the runtime
// default), or 1 below 1024 items, where a team's barriers cost more than they save. Results do not
// depend on it (every loop is written to be thread-count independent).
int MechanicsThreads(const Model& m, int64_t work);

// Gravimetric water content [-] of soil particle i: W ρw / (Vs ρs) = W / (Vs Gs) in hydraulic scenes,
// else the loading water content of the case (loading.water_content_pct / 100).
double ParticleWaterContent(const Model& m, const State& s, int32_t i);
// A pair's w: the mean of its two soil particles, or the soil particle's for a soil–boundary pair.
double PairWaterContent(const Model& m, const State& s, int32_t i, int32_t j);

// Contact area A_c of a pair with current radii: π r_min² (3D) or 2 r_min × 1 m (2D) [m²].
double ContactArea(const Model& m, double ri, double rj);

// (Re)builds MechanicsWork's bond adjacency and inertial masses when invalid or mis-sized.
void EnsureMechanicsWork(const Model& m, State& s);

// Refreshes each contact's k_n, A_c and μ from current radii and water content.
void UpdateContactParameters(const Model& m, State& s);

// Inertial masses and moments from physical ones; with motion.relaxation == "density-scaling" each
// soil particle's mass is raised (never lowered) so that its own critical step √(m/k) reaches the
// median over soil particles: all then relax at the same rate. With "fire-scaled" every soil particle
// with stiffness gets m_i = k_i t² (raised or lowered; t² the median m/k), the Jacobi preconditioner of
// the quasi-static problem. Gravity always uses the physical mass.
void RefreshInertialMasses(const Model& m, State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_MECHANICS_INIT_H_
