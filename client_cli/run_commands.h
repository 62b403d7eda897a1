// The stand-alone runner's commands: presets, preset NAME, validate CASE, run CASE|PRESET --out DIR.
// They use the engine in this process (no daemon). Like the remote commands, a command that fails
// prints one readable line (or, for an invalid case, one line per problem) to stderr and throws
// CLI::RuntimeError with one of the exit codes below.
#ifndef MUDCRACK_CLIENT_CLI_RUN_COMMANDS_H_
#define MUDCRACK_CLIENT_CLI_RUN_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "mudcrack/case.h"

namespace mudcrack::cli {

// Exit codes of the mudcrack commands (listed by `mudcrack --help`).
inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;     // the run failed: unstable, engine or I/O error
inline constexpr int kExitUsage = 2;         // invalid input or usage: bad case, unknown preset/command/option
inline constexpr int kExitCancelled = 3;     // cancelled or interrupted (SIGINT, SIGTERM)
inline constexpr int kExitOutputsFailed = 4; // the run finished but some outputs could not be written

// The exit-code table for --help.
const char* ExitCodesHelp();

// Prints each problem as "source: field: description", escaped and bounded; shared with `calibrate`.
void PrintProblems(std::FILE* out, const std::string& source, const std::vector<FieldViolation>& problems);

// Adds presets, preset, validate and run to `app`.
void AddRunCommands(CLI::App& app);

}  // namespace mudcrack::cli

#endif  // MUDCRACK_CLIENT_CLI_RUN_COMMANDS_H_
