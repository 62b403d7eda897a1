// MechanicsThreads: the model's thread count, or one thread for small loops.
#include "step/threads.h"

#include <omp.h>

namespace mudcrack {

int MechanicsThreads(const Model& m, int64_t work) {
  if (work < 1024) return 1;
  return m.threads > 0 ? m.threads : omp_get_max_threads();
}

}  // namespace mudcrack
