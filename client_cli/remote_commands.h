// The CLI's remote commands (submit, watch, jobs, show, cancel, results, download), which talk to
// mudcrackd over gRPC. main.cpp adds them beside the stand-alone runner's commands.
#ifndef MUDCRACK_CLIENT_CLI_REMOTE_COMMANDS_H_
#define MUDCRACK_CLIENT_CLI_REMOTE_COMMANDS_H_

#include <CLI/CLI.hpp>

namespace mudcrack::cli {

// Adds the remote subcommands to `app`. A command that fails throws CLI::RuntimeError(exit_code)
// after printing one readable line to stderr.
void AddRemoteCommands(CLI::App& app);

}  // namespace mudcrack::cli

#endif  // MUDCRACK_CLIENT_CLI_REMOTE_COMMANDS_H_
