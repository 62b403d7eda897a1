// ProcessCpuSeconds: the CPU time of the whole process (every thread, user + system), for the run
// summary's thread utilisation and the benchmark's CPU columns.
#ifndef MUDCRACK_UTIL_CPU_TIME_H_
#define MUDCRACK_UTIL_CPU_TIME_H_

namespace mudcrack {

// CLOCK_PROCESS_CPUTIME_ID [s]; differences of two calls are what it is for.
double ProcessCpuSeconds();

}  // namespace mudcrack

#endif  // MUDCRACK_UTIL_CPU_TIME_H_
