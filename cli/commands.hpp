#pragma once

/// @file
/// One function per subcommand, each defined in its own `cli/<name>_command.cpp`. Each adds its
/// subcommand, options and callback to the application; main() only dispatches.

namespace CLI {
class App;
}

namespace pccbf::cli {

/// The version `pccbf --version` prints and sweep manifests record.
inline constexpr const char* kPccbfVersion = "0.1.0";

/// `pccbf info BAG... [--json] [--topic role:=/name]... [--camera-ns NS]`: what a bag holds
/// (cli/info_command.cpp).
void AddInfoCommand(CLI::App& app);
/// `pccbf replay BAG --out DIR [--start S] [--duration S] [--timing nominal|recorded]
/// [--topic role:=/name]... [--camera-ns NS] [--no-stages] [--profile P]... [--config F]...
/// [--set k=v]... [--frames] [--video [--video-speed X]] [--quiet]`: the bag-time replay
/// (cli/replay_command.cpp).
void AddReplayCommand(CLI::App& app);
/// `pccbf regress BAG... (--golden G.json | --golden-dir D) [--junit FILE] [--timing ...]
/// [--profile P]... [--set k=v]... [--quiet]`: replays each bag and compares it with its golden
/// (cli/regress_command.cpp); exits 1 when one differs.
void AddRegressCommand(CLI::App& app);

/// `pccbf whatif BAG --out DIR [--set k=v]... [--sweep k=a,b,c]... [--jobs N] [--timing ...]
/// [--start S] [--duration S] [--profile P]... [--config F]... [--base k=v]... [--quiet]`: the
/// baseline and its variants replayed in parallel, and their comparison (cli/whatif_command.cpp).
void AddWhatIfCommand(CLI::App& app);

/// `pccbf sweep plan|run-item|submit|merge`: fleet sweeps from one manifest on the local cores,
/// GNU parallel or a Slurm job array (cli/sweep_command.cpp).
void AddSweepCommand(CLI::App& app);

/// The exit code main() returns after a command that ran without an error: 0 unless the
/// command set it (regress: 1 when a bag differs from its golden).
int& CommandExitCode();
/// `pccbf render BAG --at T --out PIC.png [--view panel|chase|top|camera] [--start S]
/// [--timing nominal|recorded] [--topic role:=/name]... [--profile P]... [--set k=v]...
/// [--quiet]`: one planner tick's picture (cli/render_command.cpp).
void AddRenderCommand(CLI::App& app);
/// `pccbf config show [--profile P]... [--config F]... [--set k=v]... [--json|--yaml]`: the
/// effective parameter tree and each value's source (cli/config_command.cpp).
void AddConfigCommand(CLI::App& app);
/// `pccbf sample NAME|FILE.yaml --out FILE.bag [--seconds S] [--seed N] [--compressed]
/// [--driver scripted|pccbf] [--profile P]... [--config F]... [--set k=v]... [--quiet]`,
/// `pccbf sample --list`: a synthetic field run, scripted or closed loop (cli/sample_command.cpp).
void AddSampleCommand(CLI::App& app);
/// `pccbf bench perception BAG [--compare P]... [--profile P]... [--set k=v]... [--camera-ns NS]
/// [--json] [--quiet]`: perception figures against a synthetic bag's /sim/ ground truth, one
/// run per --compare (cli/bench_command.cpp); `pccbf bench planner BAG ...`
/// (AddBenchPlannerCommand) and `pccbf bench camera` (AddBenchCameraCommand).
void AddBenchCommand(CLI::App& app);
/// `pccbf bench planner BAG [--profile P]... [--config F]... [--set k=v]... [--json] [--quiet]`:
/// the planner's solve times, iterations, constraint counts and fallbacks over a replay, with
/// the warm start on and off (cli/bench_planner_command.cpp). `bench` is the parent command.
void AddBenchPlannerCommand(CLI::App& bench);
/// `pccbf bench camera [--frames N] [--speed-frames N] [--confidence C] [--images DIR] [--json]`:
/// the simulated ZED2i's stereo depth against the stereo error model, flying points with the
/// left-right check off and on, and generation speed (cli/bench_camera_command.cpp).
void AddBenchCameraCommand(CLI::App& bench);
/// `pccbf bench table1 --out DIR [--runs R] [--seed N] [--scenario FILE.yaml] ...`: the paper's
/// Table I in closed loop against the two baselines, and `pccbf bench table1-run`, one of its
/// runs (cli/bench_table1_command.cpp). `bench` is the parent command.
void AddBenchTable1Command(CLI::App& bench);

}  // namespace pccbf::cli
