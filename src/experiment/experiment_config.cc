// The declaration of an experiment config: the sections and the structs that hold their keys.
#include "idcal/experiment/experiment_config.h"

#include <cctype>

#include "idcal/calibration/pose_selection.h"
#include "idcal/core/error.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace {

std::string CheckExperimentName(const std::string& name) {
  if (name.empty()) return "the name is empty";
  if (name == "." || name == ".." || name[0] == '.') {
    return "name '" + name + "' may not be '.' or '..' or start with '.'";
  }
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != '-') {
      return "name '" + name + "' may only contain letters, digits, '_', '.' and '-'";
    }
  }
  return "";
}

std::string CheckNotEmpty(const std::string& text) {
  return text.empty() ? "the path is empty" : "";
}

}  // namespace

void DataOptions::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("train", "pose table the protocol draws its training (and, without `test`, "
                          "test) rows from")
               .Path()
               .Check(CheckNotEmpty, ""),
           &train);
  v->Visit(Field("test", "null = evaluate with `split` on data.train; a path = hold-out protocol "
                         "(train on data.train, test on this table; `split` is ignored)")
               .Path()
               .Nullable(),
           &test);
  v->Visit(Field("dialect", "null = idcal's pose CSV; a path = a data dialect (YAML, see "
                            "configs/data/) describing the layout of both tables")
               .Path()
               .Nullable(),
           &dialect);
  v->Visit(Field("session", "null = one measurement session; a column name = the session of each "
                            "pose is that numeric column's value (a tracker station, a day): "
                            "split.kind leave_session_out and cv: session use it")
               .Nullable(),
           &session);
  v->Visit(Field("sessions", "further training tables, each one session (data.train is the first): "
                             "the sessions are the files")
               .Nullable(),
           &sessions);
  v->Visit(Field("ids", "null = every pose of data.train; a CSV with an id column (e.g. "
                        "select-poses output) = only those poses")
               .Path()
               .Nullable(),
           &ids);
  v->Visit(Field("repeated_poses", "a data.test pose whose joints equal a data.train pose's (the "
                                   "same pose in both parts, a leak): error, or warning to allow it")
               .Choices({"error", "warning"}),
           &repeated_poses);
  poses.DeclareFields(v);
}

void AblationOptions::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("learner", "learner of the ablation runs").Choices(RegressorNames()), &learner);
  v->Visit(Field("tuned", "tune the learner in every cell as the tuning section says (inner CV "
                          "on each training part; needs tuning.method)"),
           &tuned);
  v->Rest(Field("<config key>", "an ablation axis: a config key (e.g. diffusion.mu) -> list of "
                                "values; every combination of the axes is run"),
          &axes);
}

void LearningCurveOptions::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("train_sizes", "training rows of each point of the curve (needs split.kind "
                                "repeated_random with split.test_size > 0: every point is tested on "
                                "the same rows; split.repeats draws per point)")
               .Min(1),
           &train_sizes);
  std::vector<std::string> rules = {"random"};
  for (const std::string& name : NamesOf(PoseCriterionNames())) rules.push_back(name);
  rules.push_back("pipeline");
  v->Visit(Field("selection", "how each size's training poses are chosen from the pool: random, "
                              "or by a pose-selection criterion on their joint angles, or pipeline "
                              "(the integrated position variance of geometry and residual over the "
                              "pool; campaign_selection.h) (one curve per rule)")
               .Choices(rules)
               .MinItems(1),
           &selection);
  v->Visit(Field("resample_test", "each repeat draws its own test set of split.test_size poses "
                                  "(false: one test set for every repeat)"),
           &resample_test);
  v->Visit(Field("campaign", "a measurement campaign: per repeat the first size's poses at random, "
                             "then each later size adds its difference by the rule with the "
                             "geometry fitted on the poses measured so far (false: each size "
                             "chosen afresh from the nominal model)"),
           &campaign);
  v->Visit(Field("noise_mm", "pipeline rule: instrument noise per coordinate [mm]").Above(0),
           &noise_mm);
  v->Visit(Field("residual_std_mm", "pipeline rule: std-dev of the residual the geometry leaves "
                                    "before anything is measured [mm] (in a campaign later "
                                    "rounds take it from the fit; 0 = geometry only)")
               .Min(0),
           &residual_std_mm);
  v->Visit(Field("length_scale", "pipeline rule: the residual's length scale in joint ranges")
               .Above(0),
           &length_scale);
}

void TransferConfig::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("target", "null = no transfer study; a path = the pose table of another session "
                           "(same robot, other tracker station or tool mount): the pipeline is "
                           "fitted on all of data.train, then only the frame and tool are "
                           "re-registered on `poses` of the target's poses, tested on the rest")
               .Path()
               .Nullable(),
           &target);
  v->Visit(Field("poses", "numbers of target poses to re-register on (each >= 3)").Min(3).MinItems(1),
           &poses);
  v->Visit(Field("repeats", "random choices of the registration poses per number").Range(1, 100000),
           &repeats);
  VisitEnum(v,
            Field("register", "what is re-registered on the target's poses: frame (the "
                              "instrument frame; tool, links and learner kept from the source) "
                              "or frame_and_tool (a new tool mount too)"),
            TransferRegistrationNames(), &registration);
  v->Visit(Field("huber_mm", "Huber scale of the re-registration [mm]; 0 = least squares").Min(0),
           &huber_mm);
}

void OutputOptions::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("leaky_ablation", "also run the leaky ablation (ID-DE before the split), "
                                   "labelled as such"),
           &leaky_ablation);
  v->Visit(Field("figures", "write PNG figures (gnuplot)"), &figures);
  v->Visit(Field("report", "write report.html, the self-contained page of idcal report, into the "
                           "output directory (calibrate and run)"),
           &report);
}

void ExperimentConfig::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("experiment", "name of the experiment (prefix of its run directory)")
               .Check(CheckExperimentName, "[A-Za-z0-9_.-]+, not starting with '.'"),
           &experiment);
  v->Visit(Field("seed", "master seed: splits, ID-DE subsets, learners and tuners derive from it"),
           &seed);
  v->Visit(Field("threads", "worker threads (0 = all cores)").Range(0, 256), &threads);
  v->Section(Field("data", "input pose tables (CSV); relative paths are taken from the current "
                           "directory"),
             FieldsOf(&data));
  v->Section(Field("split", "how data.train is split into training and test rows"),
             FieldsOf(&split));
  v->Section(PipelineConfig::CalibrationSection(), [this](FieldVisitor* s) {
    FieldSpec model = GeometryOptions::ModelSpec();
    model.description += "; a list compares the models on the same splits";
    model.MinItems(1);
    s->Visit(model, &models);
    calibration.DeclareFields(s, /*with_model=*/false);
  });
  v->Section(PipelineConfig::ResidualsSection(),
             [this](FieldVisitor* s) { DeclareResidualFields(s, &residuals); });
  v->Section(PipelineConfig::DiffusionSection(), FieldsOf(&diffusion));
  VisitSectionList(v,
                   Field("learners", "the residual learners to evaluate, each {name: NAME, "
                                     "features: [...], parameter: value, ...}; [] = calibration "
                                     "only"),
                   &learners, std::function<std::string(const LearnerSpec&)>(
                                  [](const LearnerSpec& l) { return l.Check(); }));
  v->Section(Field("tuning", "hyper-parameter tuning by inner cross-validation on each training "
                             "part"),
             FieldsOf(&tuning));
  v->Section(Field("ablation", "a grid of config overrides, each combination run for one learner"),
             FieldsOf(&ablation));
  v->Section(Field("learning_curve", "the experiment repeated for several training-set sizes"),
             FieldsOf(&learning_curve));
  v->Section(Field("transfer", "a calibration carried to another measurement session"),
             FieldsOf(&transfer));
  v->Section(Field("outputs", "optional outputs"), FieldsOf(&outputs));
}

PipelineConfig ExperimentConfig::Pipeline(int model, int learner) const {
  PipelineConfig p;
  p.data = data.poses;
  p.calibration = calibration;
  p.calibration.model = models.at(model);
  p.residuals = residuals;
  p.diffusion = diffusion;
  if (learner >= 0) p.learner = learners.at(learner);
  p.seed = seed;
  return p;
}

bool ExperimentConfig::TunesLearner(const LearnerSpec& learner) const {
  if (tuning.method == TuningMethod::kNone) return false;
  if (tuning.learners.empty()) return true;
  for (const std::string& n : tuning.learners) {
    if (n == learner.name || n == learner.Label()) return true;
  }
  return false;
}

void ExperimentConfig::Fail(const std::string& path, const std::string& message) const {
  const auto it = locations.find(path);
  if (it == locations.end()) throw InputError(source, 0, path, message);
  FailAt(source, it->second, path, message);
}

}  // namespace idcal
