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
// Reads into *s, checking first the file's format version (an older or a newer one is InvalidArgument
// naming both), then that the file matches the model (particle and bond counts, the fingerprint).
Status ReadCheckpoint(const std::string& path, const Model& m, State* s);
// The checkpoint format version this build writes and reads.
int64_t CheckpointFormatVersion();

}  // namespace mudcrack

#endif  // MUDCRACK_IO_CHECKPOINT_H_
