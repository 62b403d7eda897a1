// MeasureMemoryFootprint: the bytes held by every per-particle and per-bond array of a Model and its
// State (capacity × element size), by group: what the bench and summary.json report as bytes per
// particle. The State's arrays are those VisitState (io/state_fields.h) names, the ones the checkpoint
// saves, plus the break list, the block rises and the implicit scheme's scratch; the Model's are listed
// in memory_footprint.cpp. Not counted: the parameter tables and the case (a few kB whatever the size).
// tests/engine/io/memory_footprint_test.cpp checks the total against every byte the two allocate.
#ifndef MUDCRACK_IO_MEMORY_FOOTPRINT_H_
#define MUDCRACK_IO_MEMORY_FOOTPRINT_H_

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

struct MemoryFootprint {  // [bytes]
  double model = 0;       // Model: initial radii and centres, prescribed velocities, volumes, bond list
  double particles = 0;   // State::particles
  double bonds = 0;       // State::bonds (history, last forces, cached parameters)
  double contacts = 0;    // State::contacts (the neighbour list and its shear springs)
  double work = 0;        // State::mech (CSR adjacency, intact-bond index, contact work arrays)
  double hydraulics = 0;  // State::hydraulics (its solver scratch included) and State::shrink
  double cracks = 0;      // State::breaks and the crack history's rises
  double other = 0;       // any State field VisitState names under another group (none today)
  double total() const { return model + particles + bonds + contacts + work + hydraulics + cracks + other; }
};

MemoryFootprint MeasureMemoryFootprint(const Model& m, const State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_IO_MEMORY_FOOTPRINT_H_
