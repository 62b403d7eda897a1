// Checkpoints: the complete mutable State in one HDF5 file, written atomically (temp file + rename),
// so that Simulation::Resume continues a run bit-identically.
#ifndef MUDCRACK_IO_CHECKPOINT_H_
#define MUDCRACK_IO_CHECKPOINT_H_

#include <string>

#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

Status WriteCheckpoint(const std::string& path, const Model& m, const State& s);
// Reads into *s, checking that the file matches the model (particle and bond counts).
Status ReadCheckpoint(const std::string& path, const Model& m, State* s);

}  // namespace mudcrack

#endif  // MUDCRACK_IO_CHECKPOINT_H_
