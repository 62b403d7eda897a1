// MakeState and ResizeState (mudcrack/state.h): the one place that sizes a State from its Model.
#include <cstddef>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {
namespace {

template <class T>
void Size(std::vector<T>& a, size_t n, const T& value) {
  if (a.size() != n) a.assign(n, value);
}
template <class T>
void Size(std::vector<T>& a, const std::vector<T>& initial) {
  if (a.size() != initial.size()) a = initial;
}

}  // namespace

void ResizeState(const Model& m, State& s) {
  const size_t n = static_cast<size_t>(m.n_particles), nb = static_cast<size_t>(m.n_bonds0());
  const Vec3 zero = Vec3::Zero();
  ParticleState& p = s.particles;
  Size(p.x, m.position0);
  Size(p.v, n, zero);
  Size(p.omega, n, zero);
  Size(p.force, n, zero);
  Size(p.torque, n, zero);
  Size(p.radius, m.radius0);
  Size(p.mass, n, 0.0);
  Size(p.inertia, n, 0.0);
  Size(p.stiffness, n, 0.0);
  BondState& b = s.bonds;
  Size(b.broken, nb, uint8_t{0});
  Size(b.gap0, nb, 0.0);
  Size(b.un_plastic, nb, 0.0);
  Size(b.us, nb, zero);
  Size(b.us_plastic, nb, zero);
  Size(b.plastic_n, nb, 0.0);
  Size(b.plastic_s, nb, 0.0);
  Size(b.damage, nb, 0.0);
  Size(b.mode_angle, nb, 0.0);
  Size(b.normal_stress, nb, 0.0);
  Size(b.force, nb, zero);
  Size(b.normal, nb, zero);
  Size(b.kn, nb, 0.0);
  Size(b.strength, nb, 0.0);
  Size(b.softening, nb, 0.0);
  Size(b.area, nb, 0.0);
}

State MakeState(const Model& m) {
  State s;
  ResizeState(m, s);
  return s;
}

}  // namespace mudcrack
