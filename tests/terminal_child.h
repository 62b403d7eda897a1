// SpawnOnTerminal and ReadUntilClosed: run a binary with a pseudo-terminal as its stdout and stderr and
// collect what it drew, for the tests of progress lines that are redrawn in place (`mudcrack run` and
// `mudcrack watch` on a terminal).
#ifndef MUDCRACK_TESTS_TERMINAL_CHILD_H_
#define MUDCRACK_TESTS_TERMINAL_CHILD_H_

#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <string>
#include <vector>

extern char** environ;

namespace mudcrack::testing {

// Starts argv (argv[0] is the binary's path) with a pseudo-terminal `columns` wide as its stdout and
// stderr, in the environment env (empty: this process's). Returns the child's pid and sets *master to the
// terminal's master side, which the caller reads (ReadUntilClosed) and closes; -1 when the terminal or the
// process could not be made.
inline pid_t SpawnOnTerminal(const std::vector<std::string>& argv, int columns, const std::vector<std::string>& env,
                             int* master) {
  *master = -1;
  const int m = posix_openpt(O_RDWR | O_NOCTTY);
  if (m < 0) return -1;
  winsize size{};
  size.ws_row = 24;
  size.ws_col = static_cast<unsigned short>(columns);
  const int slave = grantpt(m) == 0 && unlockpt(m) == 0 && ioctl(m, TIOCSWINSZ, &size) == 0
                        ? open(ptsname(m), O_RDWR | O_NOCTTY)
                        : -1;
  if (slave < 0) {
    close(m);
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, slave, 1);
  posix_spawn_file_actions_adddup2(&actions, slave, 2);
  posix_spawn_file_actions_addclose(&actions, m);
  std::vector<std::string> args = argv, vars = env;
  std::vector<char*> argp, envp;
  for (std::string& a : args) argp.push_back(a.data());
  argp.push_back(nullptr);
  for (std::string& e : vars) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argp[0], &actions, nullptr, argp.data(), env.empty() ? environ : envp.data());
  posix_spawn_file_actions_destroy(&actions);
  close(slave);
  if (rc != 0) {
    close(m);
    return -1;
  }
  *master = m;
  return pid;
}

// Everything written to the terminal until the child's side closes (read ends with EIO).
inline std::string ReadUntilClosed(int master) {
  std::string output;
  char buf[4096];
  ssize_t n = 0;
  while ((n = read(master, buf, sizeof buf)) > 0) output.append(buf, static_cast<size_t>(n));
  return output;
}

}  // namespace mudcrack::testing

#endif  // MUDCRACK_TESTS_TERMINAL_CHILD_H_
