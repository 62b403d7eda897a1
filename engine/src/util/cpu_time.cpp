// ProcessCpuSeconds (util/cpu_time.h).
#include "util/cpu_time.h"

#include <ctime>

namespace mudcrack {

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace mudcrack
