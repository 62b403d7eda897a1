// IntegrateMotion: per-particle gather of bond and contact forces, Cundall local damping, leap-frog
// update of translation and rotation, the critical step for the next step, and instability detection.
//
// Gather: each particle sums its bond and contact forces through the CSR adjacency in MechanicsWork,
// in ascending entry order: no atomics, no thread-count-dependent order, so results are bit-identical
// for any number of threads. Reductions that steer the run (the unbalanced-force ratio, the kinetic
// energy) are summed per fixed block of particles and then over blocks in order.
//
// Leap-frog (velocities at half steps): F* = F_contacts + m g (physical mass), damped per component
// F_d = F* − α |F*| sign(v), v += F_d / m_inertial Δt, x += v Δt (and the same for ω with torques).
// 2D (x–z plane): v_y = 0 and only ω_y. Boundary particles move only by their prescribed velocity;
// without one (a fixed mould) they are skipped altogether: their force, torque and stiffness are not
// gathered (nothing reads them; the loading driver's reaction needs the prescribed case).
// The relaxation method (mudcrack/relaxation_method.h) picks the integrator once per run, a strategy of
// the one moving pass (MotionParams::integrator). With Integrator::kFire ("fire", "fire-scaled") the
// local damping is replaced by FIRE (Bitzek et al. 2006), which gathers in a pass of its own: from the
// global power P = Σ F*·v + T·ω, P > 0 mixes v ← (1−α) v + α |v|/|F*| F* (ω likewise) and, after 5 such
// steps, grows the step ×1.1 (up to motion.fire_max_step critical steps) and α × 0.99; P ≤ 0 stops
// every particle, halves the step and resets α = 0.1. The sums are block-wise, so still deterministic.
// "fire-scaled" is FIRE on density-scaled masses (MassScaling::kMatchMedian, mass_properties.h): every particle has the same critical
// step, and the mixing turns v towards the scaled acceleration F*/m_i (Jacobi-preconditioned FIRE), so
// soft (wet) particles no longer creep at the step the stiffest (dry) particle allows. Scaled masses
// follow a particle that stiffens within a relaxation: when this step's Δt would exceed the method's
// largest step for it (fire_max_step critical steps with FIRE, the safety factor otherwise), its
// inertial mass and inertia are raised to just allow it, before its velocity is updated.
//
// Critical step (Eq. 41): Δt = safety · min_i min(√(m_i/k_i), √(I_i/(r_i² k_s,i))), k_i = Σ (K_n + K_s)
// over the particle's intact bonds and touching contacts (undamaged stiffness, a bound on the damaged
// one), recomputed every step from the stiffness just gathered.
//
// Instability: any non-finite force, velocity or position, or a particle moving more than half its
// radius in one step, stops the run with Status::Unstable naming the step, the particle (lowest index)
// and the quantity (for a move too far also its inertial mass, stiffness and critical step); positions
// are not updated past that point, so outputs never see NaN.
#ifndef MUDCRACK_STEP_INTEGRATION_H_
#define MUDCRACK_STEP_INTEGRATION_H_

#include <cstdint>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

Status IntegrateMotion(const Model& m, State& s);

// The critical step of Eq. 41 × safety factor from the current stiffness array; 0 if nothing touches.
double CriticalTimeStep(const Model& m, const State& s);

// Per-particle stiffness k_i (Σ K_n + K_s of intact bonds and touching contacts) into
// s.particles.stiffness, without moving anything (used before the first step).
void ComputeParticleStiffness(const Model& m, State& s);

// Recomputes MechanicsWork::bond_stiffness (Σ (K_n + K_s) of intact bonds per particle) and moves each
// particle's broken bonds behind its intact ones in bond_entry (bond_intact_end): for every particle, or
// only the two ends of the listed bonds (after they broke).
void RefreshBondStiffness(const Model& m, State& s, const std::vector<int32_t>* only);

// Stops every soil particle (v = ω = 0) and restarts FIRE as a step with P ≤ 0 does: the step halved (the
// next one's too), α = 0.1, the count of positive steps reset. RelaxToEquilibrium calls it when the
// unbalanced ratio has stalled (motion.fire_restart_steps).
void RestartFire(const Model& m, State& s);

// Kinetic energy Σ ½ m v² + ½ I ω² with the given velocities and physical masses [J].
double KineticEnergy(const Model& m, const State& s, const std::vector<Vec3>& v, const std::vector<Vec3>& omega);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_INTEGRATION_H_
