#pragma once

/// @file
/// One function per subcommand, each defined in its own `cli/<name>_command.cpp`. Each adds its
/// subcommand, options and callback to the application; main() only dispatches.

namespace CLI {
class App;
}

namespace pccbf::cli {

/// `pccbf info BAG... [--json] [--topic role:=/name]...`: what a bag holds (cli/info_command.cpp).
void AddInfoCommand(CLI::App& app);
void AddReplayCommand(CLI::App& app);
/// `pccbf config show [--profile P]... [--config F]... [--set k=v]... [--json|--yaml]`: the
/// effective parameter tree and each value's source (cli/config_command.cpp).
void AddConfigCommand(CLI::App& app);
/// `pccbf sample NAME|FILE.yaml --out FILE.bag [--seconds S] [--seed N] [--compressed]
/// [--driver scripted] [--quiet]`, `pccbf sample --list`: a synthetic field run (cli/sample_command.cpp).
void AddSampleCommand(CLI::App& app);
/// `pccbf bench perception BAG [--profile P]... [--set k=v]... [--json] [--quiet]`: perception
/// figures against a synthetic bag's /sim/ ground truth (cli/bench_command.cpp).
void AddBenchCommand(CLI::App& app);

}  // namespace pccbf::cli
