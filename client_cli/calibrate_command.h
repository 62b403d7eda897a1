// `mudcrack calibrate`: fit case parameters to targets with the engine in this process.
#ifndef MUDCRACK_CLIENT_CLI_CALIBRATE_COMMAND_H_
#define MUDCRACK_CLIENT_CLI_CALIBRATE_COMMAND_H_

#include <CLI/CLI.hpp>

namespace mudcrack::cli {

void AddCalibrateCommand(CLI::App& app);

}  // namespace mudcrack::cli

#endif  // MUDCRACK_CLIENT_CLI_CALIBRATE_COMMAND_H_
