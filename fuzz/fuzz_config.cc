// libFuzzer target: experiment configs (ParseExperimentConfig, idcal/experiment/config_loader.h),
// their --set overrides (ParseSetArgument) and the ablation grid (AblationCells).
//
// Input layout: CONFIG_YAML [\0 SET_1 [\n SET_2]]: the text after the first NUL byte gives up to
// two `--set KEY=VALUE` arguments, one a line (lines past the second are ignored).
// Run from the source tree so that relative robot files (robots/ur10.yaml) resolve.
//
// On success:
//   - ResolvedConfigYaml must read back (ParseExperimentConfig) to the same resolved YAML
//     (its documented round trip; oracle);
//   - the ablation grid must stay within kMaxAblationCells (the parser's limit) and AblationCells
//     must take less than IDCAL_FUZZ_ABLATION_SECONDS (default 1 s) of the thread's CPU time on
//     inputs under 4 KiB (CPU time: wall time doubles when other jobs share the cores, which
//     made a false finding of 54 cells in 1.34 s wall, 0.5 s CPU, under ASan).
#include <time.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "idcal/core/error.h"
#include "idcal/experiment/config_loader.h"

namespace {

std::string WithoutFirstLine(const std::string& text) {
  const size_t newline = text.find('\n');
  return newline == std::string::npos ? "" : text.substr(newline + 1);
}

// CPU time of the calling thread [s].
double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double AblationSecondsLimit() {
  static const double limit = [] {
    const char* v = std::getenv("IDCAL_FUZZ_ABLATION_SECONDS");
    return v != nullptr ? std::atof(v) : 1.0;
  }();
  return limit;
}

void CheckResolvedRoundTrip(const idcal::ExperimentConfig& config) {
  if (!idcal_fuzz::OraclesOn()) return;
  const std::string resolved = idcal::ResolvedConfigYaml(config);
  std::string again;
  try {
    again = idcal::ResolvedConfigYaml(idcal::ParseExperimentConfig(resolved, "resolved.yaml"));
  } catch (const idcal::InputError& e) {
    idcal_fuzz::Finding(std::string("ResolvedConfigYaml output is refused by "
                                     "ParseExperimentConfig: ") +
                        e.what() + "\n--- resolved YAML (first 1500 bytes):\n" +
                        resolved.substr(0, 1500));
  }
  if (WithoutFirstLine(again) != WithoutFirstLine(resolved)) {
    size_t at = 0;
    const std::string a = WithoutFirstLine(resolved), b = WithoutFirstLine(again);
    while (at < a.size() && at < b.size() && a[at] == b[at]) ++at;
    const size_t from = at > 200 ? at - 200 : 0;
    idcal_fuzz::Finding("ResolvedConfigYaml does not read back to itself; first difference at "
                        "byte " + std::to_string(at) + "\n--- first:\n" + a.substr(from, 400) +
                        "\n--- read back:\n" + b.substr(from, 400));
  }
}

void CheckAblation(const idcal::ExperimentConfig& config, size_t input_size) {
  long long cells = config.ablation.axes.empty() ? 0 : 1;
  for (const auto& axis : config.ablation.axes) {
    cells *= static_cast<long long>(axis.second.size());
    if (cells > idcal::kMaxAblationCells) {
      idcal_fuzz::Finding("ParseExperimentConfig accepted an ablation grid of more than " +
                          std::to_string(idcal::kMaxAblationCells) + " cells");
    }
  }
  const double start = ThreadSeconds();
  size_t made = 0;
  try {
    made = idcal::AblationCells(config).size();
  } catch (const idcal::InputError& e) {
    idcal_fuzz::CheckReported(e);
    static bool said = false;
    if (!said) {
      said = true;
      std::fprintf(stderr, "fuzz_config: note: AblationCells threw an InputError on a config "
                   "ParseExperimentConfig accepted (reported once): %s\n", e.what());
    }
    return;
  }
  const double seconds = ThreadSeconds() - start;
  if (made != static_cast<size_t>(cells)) {
    idcal_fuzz::Finding("AblationCells made " + std::to_string(made) + " cells, the axes give " +
                        std::to_string(cells));
  }
  if (seconds > AblationSecondsLimit() && input_size < 4096) {
    idcal_fuzz::Finding("AblationCells took " + std::to_string(seconds) + " s of CPU time for " +
                        std::to_string(made) + " cells on a " + std::to_string(input_size) +
                        "-byte input");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const idcal_fuzz::Split parts =
      idcal_fuzz::SplitAt(idcal_fuzz::AsString(data, size), std::string(1, '\0'));
  try {
    std::vector<idcal::ConfigOverride> overrides;
    if (parts.found) {
      size_t start = 0;
      while (overrides.size() < 2 && start <= parts.second.size()) {
        size_t end = parts.second.find('\n', start);
        if (end == std::string::npos) end = parts.second.size();
        overrides.push_back(idcal::ParseSetArgument(parts.second.substr(start, end - start)));
        start = end + 1;
      }
    }
    const idcal::ExperimentConfig config =
        idcal::ParseExperimentConfig(parts.first, "fuzz-config.yaml", overrides);
    CheckResolvedRoundTrip(config);
    CheckAblation(config, size);
  } catch (const idcal::InputError& e) {
    idcal_fuzz::CheckReported(e);
  }
  return 0;
}
