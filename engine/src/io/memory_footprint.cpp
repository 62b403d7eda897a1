// MeasureMemoryFootprint (io/memory_footprint.h): the State's arrays through VisitState, grouped by
// the prefix of their names, and the Model's arrays listed here.
#include "io/memory_footprint.h"

#include <cstring>
#include <vector>

#include "io/state_fields.h"

namespace mudcrack {
namespace {

template <typename T>
double Bytes(const std::vector<T>& v) {
  return static_cast<double>(v.capacity()) * static_cast<double>(sizeof(T));
}

bool HasPrefix(const char* name, const char* prefix) { return std::strncmp(name, prefix, std::strlen(prefix)) == 0; }

// VisitState's visitor: adds each array to its group (scalars hold no heap memory).
struct Adder {
  MemoryFootprint* f;
  template <typename T>
  void operator()(const char*, const T&, StateFieldLength) {}
  template <typename T>
  void operator()(const char* name, const std::vector<T>& v, StateFieldLength) {
    double* group = &f->other;
    if (HasPrefix(name, "particles/")) group = &f->particles;
    else if (HasPrefix(name, "bonds/")) group = &f->bonds;
    else if (HasPrefix(name, "contacts/")) group = &f->contacts;
    else if (HasPrefix(name, "mech/")) group = &f->work;
    else if (HasPrefix(name, "hydraulics/") || HasPrefix(name, "shrink/")) group = &f->hydraulics;
    else if (HasPrefix(name, "crack_history/")) group = &f->cracks;
    *group += Bytes(v);
  }
};

}  // namespace

MemoryFootprint MeasureMemoryFootprint(const Model& m, const State& s) {
  MemoryFootprint f;
  VisitState(s, Adder{&f});
  // what VisitState leaves out (the checkpoint writes the first two as columns; the third is scratch)
  f.cracks += Bytes(s.breaks) + Bytes(s.crack_history.rises);
  const HydraulicSolverWork& w = s.hydraulics.solver;
  f.hydraulics += Bytes(w.x) + Bytes(w.r) + Bytes(w.p) + Bytes(w.q) + Bytes(w.rhs) + Bytes(w.volume) +
                  Bytes(w.inv_diag) + Bytes(w.entry_conductance) + Bytes(w.entry_neighbor) + Bytes(w.block_sums);
  f.model = Bytes(m.radius0) + Bytes(m.position0) + Bytes(m.prescribed_velocity) + Bytes(m.solid_volume) +
            Bytes(m.volume0) + Bytes(m.bond_i) + Bytes(m.bond_j) + Bytes(m.bond_type) + Bytes(m.bond_strength_factor);
  return f;
}

}  // namespace mudcrack
