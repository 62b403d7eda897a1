// mudcrack: the command-line client. The stand-alone runner's commands (presets, preset, validate,
// run; run_commands.h) and the remote commands that talk to mudcrackd (remote_commands.h) share one
// CLI11 app; every failure ends in one of the exit codes listed by `mudcrack --help`.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "calibrate_command.h"
#include "remote_client.h"
#include "remote_commands.h"
#include "run_commands.h"

int main(int argc, char** argv) {
  CLI::App app{"mudcrack: run, validate and submit clay desiccation-cracking cases", "mudcrack"};
  app.require_subcommand(1);
  app.footer(std::string(mudcrack::cli::ExitCodesHelp()) + "\n" + mudcrack::cli::RemoteExitCodesHelp());
  mudcrack::cli::AddRunCommands(app);
  mudcrack::cli::AddCalibrateCommand(app);
  mudcrack::cli::AddRemoteCommands(app);
  // CLI11 would call an unknown command "a subcommand is required"
  if (argc > 1 && argv[1][0] != '-' &&
      app.get_subcommands([&](CLI::App* s) { return s->check_name(argv[1]); }).empty()) {
    std::fprintf(stderr, "mudcrack: unknown command \"%s\"; `mudcrack --help` lists the commands\n", argv[1]);
    return mudcrack::cli::kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // a command's own failure carries its exit code; every other parse error is a usage error
    const int code = app.exit(e);
    if (code == 0 || dynamic_cast<const CLI::RuntimeError*>(&e) != nullptr) return code;
    return mudcrack::cli::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mudcrack: internal error: %s\n", e.what());
    return mudcrack::cli::kExitRunFailed;
  }
  return mudcrack::cli::kExitOk;
}
