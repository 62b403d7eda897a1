// RunProgram: runs a program (no shell) to its end and captures what it wrote, for the Slurm
// executor's sbatch/squeue/sacct/scancel calls. The child starts with an empty signal mask and default
// dispositions (the daemon blocks SIGTERM/SIGINT in its threads), stdin from /dev/null, and is killed
// when it outlives the timeout.
#ifndef MUDCRACK_SERVER_SUBPROCESS_H_
#define MUDCRACK_SERVER_SUBPROCESS_H_

#include <string>
#include <vector>

namespace mudcrack::server {

struct ProgramResult {
  bool started = false;   // false: it could not be run (error says why)
  bool timed_out = false;
  int exit_code = -1;     // its exit status (128 + n when killed by signal n)
  std::string out;        // stdout
  std::string err;        // stderr, or why it could not be run
};

// argv[0] is looked up in PATH when it has no '/'. Output beyond 1 MiB per stream is dropped.
ProgramResult RunProgram(const std::vector<std::string>& argv, double timeout_s);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_SUBPROCESS_H_
