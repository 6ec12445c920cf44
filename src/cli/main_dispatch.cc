#include <exception>
#include <new>

#include <glog/logging.h>

#include "idcal/cli/commands.h"
#include "idcal/core/error.h"

#ifndef IDCAL_VERSION
#define IDCAL_VERSION "unknown"
#endif

namespace idcal {
namespace cli {
namespace {

const char kUsage[] =
    "usage: idcal <command> [flags]\n"
    "\n"
    "idcal calibrates industrial robots from laser-tracker measurements.\n"
    "\n"
    "commands:\n"
    "  calibrate   calibrate one kinematic error model on a pose file\n"
    "  run         run a YAML experiment (calibration models, ID-DE, learners, tuning, ablations)\n"
    "  config      describe the experiment config keys\n"
    "  fit         fit a config's pipeline on all its data and save a model bundle\n"
    "  predict     predicted true positions of joint vectors (model bundle)\n"
    "  compensate  joint commands that reach Cartesian targets (model bundle)\n"
    "  evaluate    a model bundle against measured poses (re-registering the frame on K of them)\n"
    "  export      calibrated kinematics as UR YAML, URDF or a DH table\n"
    "  import      convert a pose table in another layout (a data dialect) to idcal's pose CSV\n"
    "  robot       list the robot presets, or print a robot description (preset, YAML, URDF)\n"
    "  select-poses  which poses to measure: observability-optimal choice from candidates\n"
    "  next-poses  which poses to measure next, given the measured ones (pipeline variance)\n"
    "  report      a self-contained HTML report of a calibrate, run, fit or evaluate directory\n"
    "\n"
    "Run 'idcal <command> --help' for the flags of a command; 'idcal --version' for the version.\n"
    "Exit status: 0 success, 2 bad input (flags, configs, data), 1 internal or I/O failure (a\n"
    "full disk, a read-only directory: the message gives the system's reason).\n";

}  // namespace

int Main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  // Ceres reports through glog; idcal reports numerical trouble in its own summaries.
  FLAGS_minloglevel = google::GLOG_FATAL;
  if (args.empty()) {
    err << kUsage;
    return kExitBadInput;
  }
  const std::string& command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "--help" || command == "-h" || command == "help") {
      out << kUsage;
      return kExitOk;
    }
    if (command == "--version") {
      out << "idcal " << IDCAL_VERSION << "\n";
      return kExitOk;
    }
    if (command == "calibrate") return RunCalibrate(rest, out);
    if (command == "compare") {
      err << "idcal: 'compare' is now a config: idcal run configs/ur10_calibration.yaml (or any "
             "config with calibration.model: [dh, mdh, ...] and learners: [])\n";
      return kExitBadInput;
    }
    if (command == "run") return RunRun(rest, out);
    if (command == "config") return RunConfig(rest, out);
    if (command == "fit") return RunFit(rest, out);
    if (command == "predict") return RunPredict(rest, out);
    if (command == "compensate") return RunCompensate(rest, out);
    if (command == "export") return RunExport(rest, out);
    if (command == "evaluate") return RunEvaluate(rest, out);
    if (command == "import") return RunImport(rest, out);
    if (command == "robot") return RunRobot(rest, out);
    if (command == "select-poses") return RunSelectPoses(rest, out);
    if (command == "report") return RunHtmlReport(rest, out);
    if (command == "next-poses") return RunNextPoses(rest, out);
    err << "idcal: unknown command '" << command << "'\n\n" << kUsage;
    return kExitBadInput;
  } catch (const InputError& e) {
    err << "idcal: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const IoError& e) {
    err << "idcal: error: " << e.what() << "\n";
    return kExitInternal;
  } catch (const std::bad_alloc&) {
    err << "idcal: internal error: out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    err << "idcal: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace cli
}  // namespace idcal
