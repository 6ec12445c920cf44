// `idcal fit`, `idcal predict`, `idcal compensate`, `idcal export`: carry a calibration to the robot.
#include <algorithm>
#include <initializer_list>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <Eigen/Geometry>

#include "idcal/cli/commands.h"
#include "idcal/cli/flags.h"
#include "idcal/experiment/model_bundle.h"
#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"
#include "idcal/core/error_stats.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/csv_reader.h"
#include "idcal/data/numeric_table.h"
#include "idcal/experiment/provenance.h"
#include "idcal/pipeline/compensation_model.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/data_loading.h"
#include "idcal/kinematics/joint_chain.h"
#include "idcal/kinematics/error_terms.h"
#include "idcal/kinematics/kinematics_export.h"
#include "idcal/calibration/term_selection.h"
#include "output_files.h"

namespace idcal {
namespace cli {
namespace {


// The keys of `predict` and `compensate` (flags and --set KEY=VALUE address them).
struct UseOptions {
  std::string model;        // the bundle directory
  std::string joints;       // predict: CSV of joint vectors
  std::string targets;      // compensate: CSV of targets
  std::string seed_joints;  // compensate: CSV of start joints
  PoseFrame frame = PoseFrame::kBase;
  ExtrapolationOptions extrapolation;
  CompensateOptions compensate;

  void DeclareFields(FieldVisitor* v) {
    v->Visit(Field("model", "model bundle directory (idcal fit)").Path(), &model);
    v->Visit(Field("joints", "predict: CSV with q1..qn [rad] (and optionally id)").Path(),
             &joints);
    v->Visit(Field("targets", "compensate: CSV with x, y, z [mm] (and optionally id)").Path(),
             &targets);
    v->Visit(Field("seed_joints", "compensate: CSV with q1..qn per target to start from (empty: "
                                  "the nearest training pose)")
                 .Path(),
             &seed_joints);
    VisitEnum(v, Field("frame", "frame of the positions read and written (instrument: the "
                                "registered tracker frame of a bundle fitted on tracker data; "
                                "compensate's nominal_target is always in the base frame)"),
              PoseFrameNames(), &frame);
    v->Section(Field("extrapolation", "when a joint vector or prediction is flagged as "
                                      "extrapolating"),
               FieldsOf(&extrapolation));
    v->Section(Field("compensate", "the search for the joint command"), FieldsOf(&compensate));
  }
};

const DeclaredFlags& UseFlags(bool compensate) {
  const auto make = [](bool with_compensate) {
    UseOptions defaults;
    std::vector<KeyFlag> flags = {KeyFlag("model", "model", "DIR").Required()};
    if (with_compensate) {
      flags.push_back(KeyFlag("targets", "targets", "FILE").Required());
      flags.push_back(KeyFlag("seed-joints", "seed_joints", "FILE"));
      flags.push_back(KeyFlag("tolerance", "compensate.tolerance_mm", "MM"));
    } else {
      flags.push_back(KeyFlag("joints", "joints", "FILE").Required());
    }
    flags.push_back(KeyFlag("frame", "frame"));
    flags.push_back(KeyFlag("joint-margin", "extrapolation.joint_margin", "RAD"));
    flags.push_back(KeyFlag("max-std", "extrapolation.max_stddev_mm", "MM"));
    return DeclaredFlags(flags, FieldsOf(&defaults));
  };
  static const DeclaredFlags predict = make(false), compensating = make(true);
  return compensate ? compensating : predict;
}

// The flags and --set of `predict` / `compensate`, read through the declarations.
UseOptions ReadUseOptions(const FlagSet& flags, const std::vector<ConfigOverride>& sets,
                          bool compensate) {
  UseOptions options;
  ReadOverrides(UseFlags(compensate).Overrides(flags, sets), FieldsOf(&options),
                compensate ? "idcal compensate" : "idcal predict");
  return options;
}

// The formats `export` writes.
enum class ExportFormat { kUrYaml, kUrdf, kDhTable };
const EnumNames<ExportFormat>& ExportFormatNames() {
  static const EnumNames<ExportFormat> names = {{ExportFormat::kUrYaml, "ur-yaml"},
                                                {ExportFormat::kUrdf, "urdf"},
                                                {ExportFormat::kDhTable, "dh-table"}};
  return names;
}

// The keys of `export`.
struct ExportOptions {
  std::string model;
  ExportFormat format = ExportFormat::kUrdf;
  bool geometric_only = false;

  void DeclareFields(FieldVisitor* v) {
    v->Visit(Field("model", "model bundle directory (idcal fit)").Path(), &model);
    VisitEnum(v, Field("format", "the robot stack's format"), ExportFormatNames(), &format);
    v->Visit(Field("geometric_only", "export the geometric part of a model with error terms (the "
                                     "formats cannot carry the terms, which are then lost)"),
             &geometric_only);
  }
};

const DeclaredFlags& ExportFlags() {
  static const DeclaredFlags flags = [] {
    ExportOptions defaults;
    return DeclaredFlags({KeyFlag("model", "model", "DIR").Required(),
                          KeyFlag("format", "format").Required(),
                          KeyFlag("geometric-only", "geometric_only").Switch("true")},
                         FieldsOf(&defaults));
  }();
  return flags;
}

// A CSV cell: quoted when not empty (the reasons hold ';' and spaces, never '"').
std::string CsvText(const std::string& text) { return text.empty() ? "" : "\"" + text + "\""; }

void ReportExtrapolation(int flagged, int total, const char* what) {
  if (flagged > 0) {
    std::cerr << "warning: " << flagged << " of " << total << " " << what
              << " extrapolate beyond the training poses (see the extrapolation column)\n";
  }
}

// The target orientations of a targets file, by its header: qw, qx, qy, qz (a unit quaternion),
// rx, ry, rz (a rotation vector [rad]) or roll, pitch, yaw [rad] (R = Rz(yaw) Ry(pitch) Rx(roll)),
// none when it has none of these. Throws InputError naming the file, line and column.
std::vector<Eigen::Matrix3d> ReadTargetOrientations(const std::string& path,
                                                    const NumericColumns& targets) {
  const Eigen::Index rows = targets.values.rows();
  const auto has = [&targets](std::initializer_list<const char*> wanted) {
    for (const char* w : wanted) {
      if (!targets.HasColumn(w)) return false;
    }
    return true;
  };
  std::vector<Eigen::Matrix3d> out;
  if (has({"qw", "qx", "qy", "qz"})) {
    const NumericColumns q = ReadNumericColumns(path, {"qw", "qx", "qy", "qz"});
    for (Eigen::Index i = 0; i < q.values.rows(); ++i) {
      const Eigen::Quaterniond quaternion(q.values(i, 0), q.values(i, 1), q.values(i, 2), q.values(i, 3));
      if (std::abs(quaternion.norm() - 1.0) > 1e-3) {
        throw InputError(path, q.lines[i], "qw", "the quaternion's norm is " +
                                                     FormatNumber(quaternion.norm()) + ", not 1");
      }
      out.push_back(quaternion.normalized().toRotationMatrix());
    }
  } else if (has({"rx", "ry", "rz"})) {
    const NumericColumns r = ReadNumericColumns(path, {"rx", "ry", "rz"});
    for (Eigen::Index i = 0; i < r.values.rows(); ++i) {
      const Eigen::Vector3d v = r.values.row(i).transpose();
      out.push_back(v.norm() > 0 ? Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix()
                                 : Eigen::Matrix3d::Identity());
    }
  } else if (has({"roll", "pitch", "yaw"})) {
    const NumericColumns r = ReadNumericColumns(path, {"roll", "pitch", "yaw"});
    for (Eigen::Index i = 0; i < r.values.rows(); ++i) {
      out.push_back((Eigen::AngleAxisd(r.values(i, 2), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(r.values(i, 1), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(r.values(i, 0), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix());
    }
  }
  if (!out.empty() && static_cast<Eigen::Index>(out.size()) != rows) {
    throw InputError(path, 0, "", "orientation rows differ from the target rows");
  }
  return out;
}

// Joint vectors q1..qn [rad] of a CSV, each within the limits of the bundle's robot (as training
// poses must be). Throws InputError naming the file, line and joint.
NumericColumns ReadJointTable(const std::string& path, const CompensationModel& model) {
  return ReadJointRows(path, model.robot_geometry());
}

}  // namespace

int RunFit(const std::vector<std::string>& input, std::ostream& out) {
  FlagSet flags("fit",
                "Fits the configured pipeline (calibration, ID-DE, the first learner or the one\n"
                "--learner names) on every pose of data.train (and data.test when given; no\n"
                "split) and saves a model bundle.");
  flags.Add({"out", "DIR", "new model directory", "", true})
      .Add({"learner", "LABEL", "the entry of `learners` to fit, by label (default: the first)",
            ""})
      .Add({"force", "", "replace DIR if it is not empty", ""})
      .Add({"set", "KEY=VALUE", "override a config key (repeatable)", ""});
  std::vector<std::string> rest = input;
  const ConfigArguments positional = TakeConfigArguments(&rest);
  const std::string& config_path = positional.config_path;
  const std::vector<ConfigOverride>& overrides = positional.overrides;
  flags.Parse(rest);
  if (flags.HelpRequested()) {
    out << flags.Help();
    return kExitOk;
  }
  if (config_path.empty()) throw InputError("idcal fit: no config file given (see --help)");
  ExperimentConfig config = LoadExperimentConfig(config_path, overrides);
  if (const std::string label = flags.Get("learner"); !label.empty()) {
    const auto it = std::find_if(config.learners.begin(), config.learners.end(),
                                 [&](const LearnerSpec& l) { return l.Label() == label; });
    if (it == config.learners.end()) {
      std::string labels;
      for (const LearnerSpec& l : config.learners) labels += (labels.empty() ? "" : ", ") + l.Label();
      throw InputError(config_path, 0, "--learner",
                       "no learner labelled '" + label + "' (learners: " + labels + ")");
    }
    std::rotate(config.learners.begin(), it, it + 1);  // the chosen entry first
  }
  ExperimentTables tables = LoadExperimentTables(config);
  PoseDataset data = std::move(tables.train);
  if (tables.test) data = PoseDataset::Concatenate(data, *tables.test);
  // Problems with the config and the data before writing.
  CheckBundleData(config, data);
  RunDirectory run = RunDirectory::Create(flags.Get("out"), flags.GetSwitch("force"));
  const std::string start = UtcTimestamp();
  const CompensationModel model = FitBundleModel(config, data);
  SaveVerifiedBundle(model, &run);
  run.WriteFile("config.resolved.yaml", ResolvedConfigYaml(config));
  std::string command_line = "idcal fit " + config_path;
  for (const ConfigOverride& o : overrides) command_line += " --set " + o.path + "=" + o.value;
  JsonValue provenance =
      MakeProvenance(config_path, overrides, command_line, config.seed, start, UtcTimestamp());
  provenance.Set("poses", data.NumPoses());
  run.WriteFile("provenance.json", provenance.Dump() + "\n");
  run.Commit();
  out << "fitted " << model.kinematic_model().Name() << " + " << model.learner_name() << " on "
      << data.NumPoses() << " poses; wrote " << run.final_path() << "\n";
  return kExitOk;
}

int RunPredict(const std::vector<std::string>& args, std::ostream& out) {
  FlagSet flags("predict", "Predicted true tool position for each joint vector of a CSV.");
  UseFlags(false).AddTo(&flags);
  flags.Add({"set", "KEY=VALUE", "set any other key (extrapolation.*)", ""})
      .Add({"out", "FILE", "output CSV", "", true})
      .Add({"force", "", "replace FILE", ""});
  std::vector<ConfigOverride> sets;
  if (!ParseCommandLine(args, &flags, &sets, out)) return kExitOk;
  const UseOptions options = ReadUseOptions(flags, sets, false);
  const CompensationModel model = CompensationModel::Load(options.model);
  const ExtrapolationOptions& extrapolation = options.extrapolation;
  const PoseFrame frame = options.frame;
  model.BaseToFrame(Eigen::Vector3d::Zero(), frame);  // the frame exists
  const NumericColumns joints = ReadJointTable(options.joints, model);
  CheckOutputFile(flags.Get("out"), flags.GetSwitch("force"));
  std::ostringstream csv;
  csv << "id,calibrated_x,calibrated_y,calibrated_z,residual_x,residual_y,residual_z,"
         "predicted_x,predicted_y,predicted_z,residual_std_x,residual_std_y,residual_std_z,"
         "extrapolation\n";
  int flagged = 0;
  for (Eigen::Index i = 0; i < joints.values.rows(); ++i) {
    const FramePrediction row =
        PredictInFrame(model, joints.values.row(i).transpose(), frame, extrapolation);
    const CompensationPrediction& p = row.prediction;
    const std::string& outside = row.extrapolation;
    if (!outside.empty()) ++flagged;
    csv << joints.ids[i];
    for (const Eigen::Vector3d* v : {&p.calibrated, &p.residual, &p.compensated}) {
      for (int c = 0; c < 3; ++c) csv << "," << FormatNumber((*v)(c));
    }
    for (int c = 0; c < 3; ++c) csv << "," << (p.has_stddev ? FormatNumber(p.residual_stddev(c)) : "");
    csv << "," << CsvText(outside) << "\n";
  }
  WriteOutputFile(flags.Get("out"), csv.str());
  ReportExtrapolation(flagged, static_cast<int>(joints.values.rows()), "poses");
  out << "predicted " << joints.values.rows() << " poses (" << flagged
      << " extrapolating); wrote " << flags.Get("out") << "\n";
  return kExitOk;
}

int RunCompensate(const std::vector<std::string>& args, std::ostream& out) {
  FlagSet flags("compensate",
                "For each wanted target (x, y, z in mm, in --frame) the joint command whose predicted\n"
                "true position (calibrated FK + residual model) reaches it, and the Cartesian target\n"
                "to send to a controller that uses nominal kinematics. Joints stay within the robot's\n"
                "limits. Rows that fail say why in `status` (unreachable, singular, not_converged)\n"
                "and leave the joints and the nominal target empty.");
  UseFlags(true).AddTo(&flags);
  flags.Add({"set", "KEY=VALUE", "set any other key (compensate.*, extrapolation.*)", ""})
      .Add({"out", "FILE", "output CSV", "", true})
      .Add({"force", "", "replace FILE", ""});
  std::vector<ConfigOverride> sets;
  if (!ParseCommandLine(args, &flags, &sets, out)) return kExitOk;
  const UseOptions use = ReadUseOptions(flags, sets, true);
  const CompensationModel model = CompensationModel::Load(use.model);
  const ExtrapolationOptions& extrapolation = use.extrapolation;
  const NumericColumns targets = ReadNumericColumns(use.targets, {"x", "y", "z"});
  // The bound of measured coordinates (1 km): beyond it a target is a unit or typing error.
  for (Eigen::Index i = 0; i < targets.values.rows(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(targets.values(i, c)) > kMaxCoordinateMm) {
        throw InputError(use.targets, targets.lines[i], std::string(1, "xyz"[c]),
                         FormatNumber(targets.values(i, c)) +
                             " mm is beyond 1 km from the base: not a target (a unit error?)");
      }
    }
  }
  const std::vector<Eigen::Matrix3d> orientations =
      ReadTargetOrientations(use.targets, targets);
  if (!orientations.empty() && use.compensate.orientation == OrientationMode::kFree) {
    throw InputError(use.targets, 1, "compensate.orientation",
                     "the targets give orientations, but compensate.orientation is free");
  }
  NumericColumns seeds;
  const bool seeded = !use.seed_joints.empty();
  if (seeded) {
    seeds = ReadJointTable(use.seed_joints, model);
    if (seeds.values.rows() != targets.values.rows()) {
      throw InputError(use.seed_joints, 0, "", "one seed row per target needed");
    }
  }
  const PoseFrame frame = use.frame;
  model.BaseToFrame(Eigen::Vector3d::Zero(), frame);  // the frame exists
  const CompensateOptions& options = use.compensate;
  CheckOutputFile(flags.Get("out"), flags.GetSwitch("force"));
  std::ostringstream csv;
  csv << "id";
  for (const std::string& q : JointColumns(model.NumJoints())) csv << "," << q;
  csv << ",predicted_x,predicted_y,predicted_z,error_mm,orientation_error_deg,joint_change_deg,"
         "iterations,status,nominal_target_x,nominal_target_y,nominal_target_z,extrapolation\n";
  double worst_orientation = 0, worst_joint = 0;
  int failed = 0, flagged = 0;
  const auto start = std::chrono::steady_clock::now();
  for (Eigen::Index i = 0; i < targets.values.rows(); ++i) {
    const Eigen::VectorXd seed = seeded
                                     ? Eigen::VectorXd(seeds.values.row(i).transpose())
                                     : Eigen::VectorXd();
    const FrameCompensation row =
        CompensateInFrame(model, targets.values.row(i).transpose(), seed, options, frame,
                          extrapolation, orientations.empty() ? nullptr : &orientations[i]);
    const CompensationResult& r = row.result;
    const std::string& outside = row.extrapolation;
    const Eigen::Vector3d& predicted = row.predicted;
    if (!row.ok()) ++failed;
    if (!std::isnan(r.orientation_error_deg)) {
      worst_orientation = std::max(worst_orientation, r.orientation_error_deg);
    }
    worst_joint = std::max(worst_joint, r.joint_change_deg);
    if (!outside.empty()) ++flagged;
    // A row that failed carries no command a controller could send: no joints, no nominal target
    // (predicted_* and error_mm say where the search stopped).
    const auto command = [&](double v) { return row.ok() ? FormatNumber(v) : std::string(); };
    csv << targets.ids[i];
    for (int j = 0; j < r.q.size(); ++j) csv << "," << command(r.q(j));
    csv << "," << FormatNumber(predicted(0)) << "," << FormatNumber(predicted(1)) << ","
        << FormatNumber(predicted(2)) << "," << FormatNumber(r.error_mm) << ","
        << (std::isnan(r.orientation_error_deg) ? "" : FormatNumber(r.orientation_error_deg)) << ","
        << FormatNumber(r.joint_change_deg) << "," << r.iterations
        << "," << r.status << "," << command(r.nominal_target(0)) << ","
        << command(r.nominal_target(1)) << "," << command(r.nominal_target(2)) << ","
        << CsvText(outside) << "\n";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteOutputFile(flags.Get("out"), csv.str());
  ReportExtrapolation(flagged, static_cast<int>(targets.values.rows()), "joint commands");
  out << "compensated " << targets.values.rows() << " targets (" << failed << " not reached, "
      << flagged << " extrapolating; largest joint change from the seed " << worst_joint
      << " deg, largest orientation error "
      << (options.orientation == OrientationMode::kKeep ? FormatNumber(worst_orientation) + " deg"
                                                          : std::string("not kept (orientation free)"))
      << ") in "
      << seconds * 1e3 << " ms; wrote " << flags.Get("out") << "\n";
  return kExitOk;
}

int RunExport(const std::vector<std::string>& args, std::ostream& out) {
  FlagSet flags("export", "The calibrated kinematics in a robot stack's format.");
  ExportFlags().AddTo(&flags);
  flags.Add({"out", "FILE", "output file (default: standard output)", ""})
      .Add({"force", "", "replace FILE", ""});
  flags.Parse(args);
  if (flags.HelpRequested()) {
    out << flags.Help();
    return kExitOk;
  }
  ExportOptions options;
  ReadOverrides(ExportFlags().Overrides(flags), FieldsOf(&options), "idcal export");
  const CompensationModel model = CompensationModel::Load(options.model);
  const std::string format = EnumToName(ExportFormatNames(), options.format);
  const KinematicModel& geometric = GeometricPart(model.kinematic_model());
  const Eigen::VectorXd params = model.parameters().head(geometric.NumParameters());
  const std::vector<const JointErrorTerm*> terms = ErrorTermsOf(model.kinematic_model());
  // What the format cannot carry: error terms and a learned residual. Refused unless asked, with
  // what dropping them costs on the bundle's training poses.
  const PoseDataset& training = model.training_poses();
  const PipelinePrediction prediction =
      options.geometric_only ? PipelinePrediction() : model.pipeline().Predict(training);
  const bool learner = prediction.residual.size() > 0 && prediction.residual.cwiseAbs().maxCoeff() > 0;
  if ((!terms.empty() || learner) && !options.geometric_only) {
    std::vector<ErrorTermSpec> specs;
    for (const JointErrorTerm* t : terms) specs.push_back(t->Spec());
    std::string dropped;
    if (!terms.empty()) dropped = "the error terms (" + TermsLabel(specs) + ")";
    if (learner) {
      dropped += (dropped.empty() ? "" : " and ") + std::string("the learned residual (") +
                 model.learner_name() + ")";
    }
    const Eigen::MatrixXd measured = model.pipeline().geometry().InBase(training).measured;
    const ErrorStats whole = PositionErrorStats(prediction.compensated, measured);
    const ErrorStats links = PositionErrorStats(
        geometric.Positions(params, training.q), measured);
    char buffer[320];
    std::snprintf(buffer, sizeof(buffer),
                  "; on the bundle's %d training poses the exported geometric part alone has a "
                  "mean error of %.4g mm (max %.4g), the whole pipeline %.4g mm (max %.4g)",
                  whole.n, links.mean_mm, links.max_mm, whole.mean_mm, whole.max_mm);
    throw InputError("export: the " + format + " format cannot carry " + dropped + buffer +
                     "; pass --geometric-only to export the geometric part alone, without them");
  }
  JointChain chain;
  std::string text;
  try {
    chain = ExtractJointChain(geometric, params);
    // The robot file's names for the robot and its joints.
    const RobotGeometry& robot = model.robot_geometry();
    if (static_cast<int>(robot.joint_names.size()) == chain.NumJoints()) {
      chain.joint_names = robot.joint_names;
    }
    switch (options.format) {
      case ExportFormat::kUrdf:
      {
        std::vector<double> lower, upper;  // the robot's usable ranges, as idcal applies them
        for (int j = 0; j < robot.NumJoints(); ++j) {
          lower.push_back(robot.LowerLimit(j));
          upper.push_back(robot.UpperLimit(j));
        }
        text = ExportUrdf(chain, robot.name.empty() ? std::string("robot") : robot.name, lower,
                          upper);
      }
        break;
      case ExportFormat::kUrYaml:
        text = ExportUrYaml(chain);
        break;
      case ExportFormat::kDhTable:
        text = ExportDhTable(geometric, params);
        break;
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("export: ") + e.what());
  }
  if (flags.Has("out")) {
    CheckOutputFile(flags.Get("out"), flags.GetSwitch("force"));
    WriteOutputFile(flags.Get("out"), text);
    out << "wrote " << flags.Get("out") << "\n";
  } else {
    out << text;
  }
  return kExitOk;
}

}  // namespace cli
}  // namespace idcal
