// MechanicsThreads: the OpenMP team size of a mechanical loop.
#ifndef MUDCRACK_STEP_THREADS_H_
#define MUDCRACK_STEP_THREADS_H_

#include <cstdint>

#include "mudcrack/model.h"

namespace mudcrack {

// OpenMP threads for a mechanical loop over `work` items: the model's `threads` (0: the runtime
// default), or 1 below 1024 items, where a team's barriers cost more than they save. Results do not
// depend on it (every loop is written to be thread-count independent).
int MechanicsThreads(const Model& m, int64_t work);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_THREADS_H_
