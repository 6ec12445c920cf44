// The `idcal` command-line front end: subcommands as functions, so tests can drive them
// in-process. Exit status: 0 success, 2 bad input (flags, data files), 1 internal failure.
#ifndef IDCAL_CLI_COMMANDS_H_
#define IDCAL_CLI_COMMANDS_H_

#include <ostream>
#include <string>
#include <vector>

#include "idcal/cli/flags.h"
#include "idcal/experiment/experiment_config.h"

namespace idcal {
namespace cli {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

// Dispatches args (without the program name) to a subcommand; catches every exception and maps
// it to an exit status with a one-line message on `err`.
int Main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `idcal calibrate`: one model on a training file (and an optional test file).
int RunCalibrate(const std::vector<std::string>& args, std::ostream& out);
// `idcal run CONFIG.yaml [--out DIR] [--force] [--set key=value ...]`.
int RunRun(const std::vector<std::string>& args, std::ostream& out);
// `idcal fit`, `predict`, `compensate`, `export` (model bundles on the robot).
int RunFit(const std::vector<std::string>& args, std::ostream& out);
int RunPredict(const std::vector<std::string>& args, std::ostream& out);
int RunCompensate(const std::vector<std::string>& args, std::ostream& out);
int RunExport(const std::vector<std::string>& args, std::ostream& out);
// `idcal evaluate --model DIR --poses FILE [--register K] --out DIR`: a bundle on new measurements.
int RunEvaluate(const std::vector<std::string>& args, std::ostream& out);
// `idcal import --dialect D.yaml --in RAW.csv --out POSES.csv [--force]`: a table in another layout
// (data dialect) converted to idcal's pose CSV.
int RunImport(const std::vector<std::string>& args, std::ostream& out);
// `idcal robot [--show NAME|FILE]`: presets, or a robot description as idcal reads it.
int RunRobot(const std::vector<std::string>& args, std::ostream& out);
// idcal select-poses: which poses to measure.
int RunSelectPoses(const std::vector<std::string>& args, std::ostream& out);
// idcal next-poses: which poses to measure next, given the measured ones.
int RunNextPoses(const std::vector<std::string>& args, std::ostream& out);
// `idcal report DIR [--out FILE] [--force]`: a self-contained HTML report of an output directory
// (named so, not RunReport, because idcal::RunReport is the runner's result struct).
int RunHtmlReport(const std::vector<std::string>& args, std::ostream& out);
// `idcal config [--describe | --markdown | --check FILE]`.
int RunConfig(const std::vector<std::string>& args, std::ostream& out);

// The arguments of the config-driven commands (run, fit, config): every "--set K=V" / "--set=K=V"
// (repeatable) and, when the first remaining argument is not a flag, the config file. Both are
// removed from args. Throws InputError on a --set without key=value.
struct ConfigArguments {
  std::string config_path;
  std::vector<ConfigOverride> overrides;
};
ConfigArguments TakeConfigArguments(std::vector<std::string>* args);

// The command line of a command that takes flags and --set KEY=VALUE but no config file: the
// --set pairs into *sets, the rest parsed by `flags`. False when --help was asked (the help is
// then written to `out`). Throws InputError on a positional argument or a bad flag.
bool ParseCommandLine(const std::vector<std::string>& args, FlagSet* flags,
                      std::vector<ConfigOverride>* sets, std::ostream& out);

}  // namespace cli
}  // namespace idcal

#endif  // IDCAL_CLI_COMMANDS_H_
