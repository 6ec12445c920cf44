#include <iostream>

#include "idcal/cli/commands.h"
#include "idcal/core/error.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/runner.h"

namespace idcal {
namespace cli {

ConfigArguments TakeConfigArguments(std::vector<std::string>* args) {
  ConfigArguments out;
  std::vector<std::string> rest;
  for (size_t i = 0; i < args->size(); ++i) {
    const std::string& a = (*args)[i];
    if (a == "--set") {
      if (i + 1 >= args->size()) throw InputError("--set needs key=value");
      out.overrides.push_back(ParseSetArgument((*args)[++i]));
    } else if (a.rfind("--set=", 0) == 0) {
      out.overrides.push_back(ParseSetArgument(a.substr(6)));
    } else {
      rest.push_back(a);
    }
  }
  if (!rest.empty() && rest[0].rfind("--", 0) != 0) {
    out.config_path = rest[0];
    rest.erase(rest.begin());
  }
  *args = rest;
  return out;
}

bool ParseCommandLine(const std::vector<std::string>& args, FlagSet* flags,
                      std::vector<ConfigOverride>* sets, std::ostream& out) {
  std::vector<std::string> rest = args;
  const ConfigArguments positional = TakeConfigArguments(&rest);
  if (!positional.config_path.empty()) {
    throw InputError("idcal " + flags->command() + ": unexpected argument '" +
                     positional.config_path + "' (see --help)");
  }
  flags->Parse(rest);
  if (flags->HelpRequested()) {
    out << flags->Help();
    return false;
  }
  *sets = positional.overrides;
  return true;
}

int RunRun(const std::vector<std::string>& input, std::ostream& out) {
  FlagSet flags("run",
                "Runs a YAML experiment: geometric calibration, ID-DE, learners with and without\n"
                "diffusion, tuning and ablations under a leak-free protocol; writes a new run\n"
                "directory (results/<experiment>/<UTC time>/ unless --out) with the resolved\n"
                "config, provenance, metrics.json, per-split results, predictions, tables and\n"
                "figures. 'idcal config --describe' lists every key.\n\n"
                "The directory is built as DIR.tmp-PID-N and renamed into place when complete;\n"
                "DIR.lock claims DIR meanwhile, so a second run to the same DIR is refused at once.\n"
                "A failed run is kept as DIR.failed-PID-N. A run killed by SIGTERM or SIGKILL leaves\n"
                "DIR.tmp-PID-N and DIR.lock behind; the next run to the same DIR removes them once\n"
                "that process is gone.");
  flags.Add({"config", "FILE", "experiment config (also accepted as the first argument)", ""})
      .Add({"out", "DIR", "run directory (must not exist or be empty unless --force)", ""})
      .Add({"force", "", "replace DIR if it is not empty", ""})
      .Add({"set", "KEY=VALUE", "override a key by its dotted path; repeatable "
                                "(--set diffusion.mu=[0.98])", ""})
      .Add({"quiet", "", "no progress lines on stderr", ""});
  std::vector<std::string> args = input;
  const ConfigArguments positional = TakeConfigArguments(&args);
  const std::vector<ConfigOverride>& overrides = positional.overrides;
  std::string config_path = positional.config_path;
  flags.Parse(args);
  if (flags.HelpRequested()) {
    out << flags.Help();
    return kExitOk;
  }
  if (flags.Has("config")) config_path = flags.Get("config");
  if (config_path.empty()) throw InputError("idcal run: no config file given (see --help)");
  RunOptions options;
  options.config_path = config_path;
  options.overrides = overrides;
  options.out_dir = flags.Get("out");
  options.force = flags.GetSwitch("force");
  options.progress = flags.GetSwitch("quiet") ? nullptr : &std::cerr;
  options.command_line = "idcal run " + config_path;
  for (const ConfigOverride& o : overrides) options.command_line += " --set " + o.path + "=" + o.value;
  const RunReport report = RunExperiment(options);
  for (const std::string& w : report.warnings) std::cerr << "warning: " << w << "\n";
  out << report.summary << "\n";
  if (!report.timings.empty()) out << "time: " << report.timings << "\n";
  out << "wrote " << report.run_dir << " (" << report.seconds << " s)\n";
  return kExitOk;
}

int RunConfig(const std::vector<std::string>& args, std::ostream& out) {
  FlagSet flags("config", "Documents the experiment config keys.");
  flags.Add({"describe", "", "print every key: type, default, allowed values, description", ""})
      .Add({"markdown", "", "print the key reference as Markdown (configs/README.md)", ""})
      .Add({"check", "FILE", "load FILE (with --set overrides) and print the resolved config", ""});
  std::vector<std::string> rest = args;
  const std::vector<ConfigOverride> overrides = TakeConfigArguments(&rest).overrides;
  flags.Parse(rest);
  if (flags.HelpRequested()) {
    out << flags.Help();
    return kExitOk;
  }
  if (flags.GetSwitch("markdown")) {
    out << ConfigKeysMarkdown();
  } else if (flags.Has("check")) {
    out << ResolvedConfigYaml(LoadExperimentConfig(flags.Get("check"), overrides));
  } else {
    out << DescribeConfigKeys();
  }
  return kExitOk;
}

}  // namespace cli
}  // namespace idcal
