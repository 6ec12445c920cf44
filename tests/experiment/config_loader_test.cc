#include "idcal/experiment/config_loader.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include "idcal/calibration/calibrator.h"
#include "idcal/core/error.h"
#include "idcal/pipeline/feature_transform.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace {

ExperimentConfig Parse(const std::string& yaml, const std::vector<ConfigOverride>& overrides = {}) {
  return ParseExperimentConfig(yaml, "test.yaml", overrides);
}

// Runs `parse`, which must throw an InputError at `line` / `field` whose message holds every
// fragment.
void ExpectInputError(const std::function<void()>& parse, int line, const std::string& field,
                      const std::vector<std::string>& fragments,
                      const std::string& file = "test.yaml") {
  try {
    parse();
    ADD_FAILURE() << "no InputError (expected field '" << field << "')";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    for (const std::string& fragment : fragments) {
      EXPECT_NE(e.message().find(fragment), std::string::npos)
          << "'" << fragment << "' not in: " << e.what();
    }
  }
}

void ExpectParseError(const std::string& yaml, int line, const std::string& field,
                      const std::vector<std::string>& fragments) {
  ExpectInputError([&] { Parse(yaml); }, line, field, fragments);
}

std::vector<std::string> Texts(const std::vector<ConfigNode>& values) {
  std::vector<std::string> out;
  for (const ConfigNode& v : values) out.push_back(ToFlowYamlText(v));
  return out;
}

const char kFullConfig[] = R"(experiment: full-run.1
seed: 7
threads: 2
data:
  train: data/a.csv
  test: data/b.csv
split: {kind: kfold, train_size: 42, train_fraction: 0.6, repeats: 3, folds: 4, shuffle: false}
calibration: {model: cpc, robot: ur10e, loss: "huber:0.5"}
residuals: {source: columns}
diffusion: {enabled: false, membership: trapezoidal, skew: symmetric, mu: [0.97, 0.98],
            samples: -1, weights: false, printed_eq7: true, plateau_fraction: 0.25}
learners:
  - {name: gbdt, n_estimators: 50, learning_rate: 0.2, max_depth: 2, loss: huber}
  - name: svr
    C: 1.0
    epsilon: 1
    standardize: true
tuning:
  method: grid
  per_axis: false
  inner_folds: 3
  learners: [gbdt]
  grid: {learner.max_depth: [2, 3], diffusion.samples: [0, 65], diffusion.membership: [normal]}
  space:
    - {key: learner.learning_rate, kind: continuous, lower: 0.01, upper: 0.3, log: true}
    - {key: diffusion.membership, kind: choice, choices: [normal, triangular]}
  algorithm: GN_CRS2_LM
  max_evaluations: 40
  local_algorithm: LN_BOBYQA
  local_evaluations: 10
ablation:
  learner: svr
  diffusion.mu: [[0.97], [0.98], 0.99]
  diffusion.samples: [0, 20]
outputs: {leaky_ablation: true, figures: false}
)";

TEST(ConfigLoader, EmptyConfigTakesTheStructDefaults) {
  const ExperimentConfig config = Parse("");
  const ExperimentConfig defaults;
  EXPECT_EQ(config.source, "test.yaml");
  EXPECT_EQ(config.experiment, defaults.experiment);
  EXPECT_EQ(config.seed, 0u);
  EXPECT_EQ(config.threads, 0);
  EXPECT_EQ(config.data.train, defaults.data.train);
  EXPECT_TRUE(config.data.test.empty());
  EXPECT_EQ(config.split.kind, SplitKind::kRepeatedRandom);
  EXPECT_EQ(config.split.train_size, defaults.split.train_size);
  EXPECT_EQ(config.models, std::vector<std::string>{"mcpc"});
  EXPECT_EQ(config.calibration.model, "mcpc");
  EXPECT_EQ(config.calibration.calibrator.loss.kind, LossKind::kNone);
  EXPECT_EQ(config.residuals, ResidualSource::kCalibration);
  EXPECT_TRUE(config.diffusion.enabled);
  EXPECT_EQ(config.diffusion.options.mu, std::vector<double>({0.99}));
  EXPECT_EQ(config.diffusion.options.samples, DiffusionOptions().samples);
  ASSERT_EQ(config.learners.size(), 1u);
  EXPECT_EQ(config.learners[0].name, "gbdt");
  EXPECT_EQ(config.learners[0].features, std::vector<std::string>{"q"});
  EXPECT_TRUE(config.learners[0].params.empty());
  EXPECT_EQ(config.tuning.method, TuningMethod::kNone);
  EXPECT_EQ(config.tuning.nlopt.algorithm, "GN_DIRECT_L");
  EXPECT_TRUE(config.tuning.nlopt.local_algorithm.empty());
  EXPECT_TRUE(config.ablation.axes.empty());
  EXPECT_EQ(config.ablation.learner, "gbdt");
  EXPECT_FALSE(config.outputs.leaky_ablation);
  EXPECT_TRUE(config.outputs.figures);
  // Sections given as null or {} mean the same; so does a key given as null.
  EXPECT_EQ(ResolvedConfigYaml(Parse("split:\ndiffusion: {}\nseed: null\nexperiment:\n")),
            ResolvedConfigYaml(config));
  // The library structs are the config: their defaults are the config's defaults.
  EXPECT_EQ(config.calibration.calibrator.max_iterations, CalibratorOptions().max_iterations);
  EXPECT_EQ(config.split.repeats, SplitOptions().repeats);
  EXPECT_EQ(config.tuning.inner_folds, TuningOptions().inner_folds);
}

TEST(ConfigLoader, EveryCalibratorOptionIsAKey) {
  const ExperimentConfig c = Parse(
      "calibration: {model: [dh, mcpc], solver: sparse_cholesky, max_iterations: 7,\n"
      "  function_tolerance: 1e-9, gradient_tolerance: 1e-8, parameter_tolerance: 1e-7,\n"
      "  solver_threads: 2, covariance: false, rank_tolerance: 1e-5,\n"
      "  zero_column_tolerance: 1e-9, fix: [tool_x, base_tz]}\n");
  const CalibratorOptions& o = c.calibration.calibrator;
  EXPECT_EQ(c.models, (std::vector<std::string>{"dh", "mcpc"}));
  EXPECT_EQ(o.linear_solver, LinearSolverKind::kSparseCholesky);
  EXPECT_EQ(o.max_iterations, 7);
  EXPECT_DOUBLE_EQ(o.function_tolerance, 1e-9);
  EXPECT_DOUBLE_EQ(o.gradient_tolerance, 1e-8);
  EXPECT_DOUBLE_EQ(o.parameter_tolerance, 1e-7);
  EXPECT_EQ(o.num_threads, 2);
  EXPECT_FALSE(o.compute_covariance);
  EXPECT_DOUBLE_EQ(o.identifiability.rank_tolerance, 1e-5);
  EXPECT_DOUBLE_EQ(o.identifiability.zero_column_tolerance, 1e-9);
  EXPECT_EQ(o.identifiability.force_fixed, (std::vector<std::string>{"tool_x", "base_tz"}));
  EXPECT_EQ(c.Pipeline(1, 0).calibration.model, "mcpc");
  ExpectParseError("calibration: {model: [mdh, mdh]}\n", 1, "calibration.model", {"listed twice"});
  ExpectParseError("calibration: {solver: cholmod}\n", 1, "calibration.solver",
                   {"valid: dense_qr, dense_normal_cholesky, sparse_cholesky"});
  ExpectParseError("calibration: {rank_tolerance: 1}\n", 1, "calibration.rank_tolerance",
                   {"(0, 1)"});
  // A calibration-only experiment.
  EXPECT_TRUE(Parse("learners: []\n").learners.empty());
}

TEST(ConfigLoader, FullConfigFillsEveryStruct) {
  const ExperimentConfig c = Parse(kFullConfig);
  EXPECT_EQ(c.experiment, "full-run.1");
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.split.seed, 7u);
  EXPECT_EQ(c.threads, 2);
  EXPECT_EQ(c.data.train, "data/a.csv");
  EXPECT_EQ(c.data.test, "data/b.csv");
  EXPECT_EQ(c.split.kind, SplitKind::kKFold);
  EXPECT_EQ(c.split.train_size, 42);
  EXPECT_DOUBLE_EQ(c.split.train_fraction, 0.6);
  EXPECT_EQ(c.split.repeats, 3);
  EXPECT_EQ(c.split.folds, 4);
  EXPECT_FALSE(c.split.shuffle);
  EXPECT_EQ(c.calibration.model, "cpc");
  EXPECT_EQ(c.calibration.robot, "ur10e");
  EXPECT_EQ(LossSpecToString(c.calibration.calibrator.loss), "huber:0.5");
  EXPECT_EQ(c.residuals, ResidualSource::kColumns);
  EXPECT_FALSE(c.diffusion.enabled);
  const DiffusionOptions& d = c.diffusion.options;
  EXPECT_EQ(d.membership, "trapezoidal");
  EXPECT_EQ(d.skew, "symmetric");
  EXPECT_EQ(d.mu, std::vector<double>({0.97, 0.98}));
  EXPECT_EQ(d.samples, -1);
  EXPECT_FALSE(d.weights);
  EXPECT_TRUE(d.printed_eq7);
  EXPECT_DOUBLE_EQ(d.plateau_fraction, 0.25);

  ASSERT_EQ(c.learners.size(), 2u);
  EXPECT_EQ(c.learners[0].name, "gbdt");
  EXPECT_EQ(c.locations.at("learners[0]").line, 13);
  EXPECT_EQ(*c.learners[0].params.Find("n_estimators"), ParamValue(50LL));
  EXPECT_EQ(*c.learners[0].params.Find("learning_rate"), ParamValue(0.2));
  EXPECT_EQ(*c.learners[0].params.Find("loss"), ParamValue(std::string("huber")));
  EXPECT_EQ(c.learners[1].name, "svr");
  EXPECT_EQ(c.locations.at("learners[1]").line, 14);
  EXPECT_EQ(*c.learners[1].params.Find("C"), ParamValue(1.0));        // a number with a '.'
  EXPECT_EQ(*c.learners[1].params.Find("epsilon"), ParamValue(1LL));  // an integer literal
  EXPECT_EQ(*c.learners[1].params.Find("standardize"), ParamValue(true));

  const TuningOptions& t = c.tuning;
  EXPECT_EQ(t.method, TuningMethod::kGrid);
  EXPECT_EQ(t.inner_folds, 3);
  EXPECT_EQ(t.learners, std::vector<std::string>({"gbdt"}));
  ASSERT_EQ(t.grid.size(), 3u);
  const std::vector<ParamMap> points = t.Grid().Points();
  EXPECT_EQ(t.grid[0].first, "learner.max_depth");
  EXPECT_EQ(points.size(), 4u);
  EXPECT_EQ(*points[0].Find("learner.max_depth"), ParamValue(2LL));
  EXPECT_EQ(*points[3].Find("learner.max_depth"), ParamValue(3LL));
  EXPECT_EQ(t.grid[1].first, "diffusion.samples");
  EXPECT_EQ(*points[1].Find("diffusion.samples"), ParamValue(65LL));
  EXPECT_EQ(*points[0].Find("diffusion.membership"), ParamValue(std::string("normal")));
  ASSERT_EQ(t.space.size(), 2u);
  EXPECT_EQ(t.space[0].name, "learner.learning_rate");
  EXPECT_EQ(t.space[0].kind, SearchDimension::Kind::kContinuous);
  EXPECT_DOUBLE_EQ(t.space[0].lower, 0.01);
  EXPECT_DOUBLE_EQ(t.space[0].upper, 0.3);
  EXPECT_TRUE(t.space[0].log_scale);
  EXPECT_EQ(t.space[1].kind, SearchDimension::Kind::kChoice);
  EXPECT_EQ(t.space[1].choices, std::vector<std::string>({"normal", "triangular"}));
  EXPECT_EQ(t.nlopt.algorithm, "GN_CRS2_LM");
  EXPECT_EQ(t.nlopt.max_evaluations, 40);
  EXPECT_EQ(t.nlopt.local_algorithm, "LN_BOBYQA");
  EXPECT_EQ(t.nlopt.local_evaluations, 10);

  EXPECT_EQ(c.ablation.learner, "svr");
  ASSERT_EQ(c.ablation.axes.size(), 2u);
  EXPECT_EQ(c.ablation.axes[0].first, "diffusion.mu");
  EXPECT_EQ(Texts(c.ablation.axes[0].second), std::vector<std::string>({"[0.97]", "[0.98]", "0.99"}));
  EXPECT_EQ(c.ablation.axes[1].first, "diffusion.samples");
  EXPECT_EQ(Texts(c.ablation.axes[1].second), std::vector<std::string>({"0", "20"}));
  EXPECT_TRUE(c.outputs.leaky_ablation);
  EXPECT_FALSE(c.outputs.figures);
}

TEST(ConfigLoader, ASingleMembershipValueIsAOneElementList) {
  EXPECT_EQ(Parse("diffusion: {mu: 0.95}").diffusion.options.mu, std::vector<double>({0.95}));
}

TEST(ConfigLoader, UnknownKeysListTheValidOnesAtTheirLevel) {
  ExpectParseError("experiment: a\nfoo: 1\n", 2, "foo",
                   {"unknown key 'foo'", "valid: experiment, seed, threads, data, split"});
  ExpectParseError(
      "split:\n  kind: kfold\n  kindd: 3\n", 3, "split.kindd",
      {"unknown key 'kindd'", "valid: kind, train_size, train_fraction, test_size, repeats, folds, shuffle"});
  ExpectParseError("tuning:\n  space:\n    - {key: learner.C, lowr: 1}\n", 3,
                   "tuning.space[0].lowr", {"valid: key, kind, lower, upper, log, choices"});
  ExpectParseError("seed: 1\nseed: 2\n", 2, "seed", {"given twice"});
}

TEST(ConfigLoader, WrongTypesSayWhatWasExpected) {
  ExpectParseError("seed: abc\n", 1, "seed", {"expected an integer", "'abc'"});
  ExpectParseError("threads: 1.5\n", 1, "threads", {"expected an integer"});
  ExpectParseError("diffusion:\n  enabled: 3\n", 2, "diffusion.enabled",
                   {"expected true or false"});
  ExpectParseError("split: 5\n", 1, "split", {"expected a map"});
  ExpectParseError("data: {train: [a, b]}\n", 1, "data.train", {"expected a path", "got a list"});
  ExpectParseError("split:\n  train_fraction: half\n", 2, "split.train_fraction",
                   {"expected a number"});
  ExpectParseError("learners: {name: gbdt}\n", 1, "learners", {"expected a list"});
  ExpectParseError("\n\nlearners:\n  - gbdt\n", 4, "learners[0]", {"expected a map"});
  ExpectParseError("learners:\n  - {name: null}\n", 2, "learners[0]", {"missing required key 'name'"});
}

TEST(ConfigLoader, OutOfBoundsNumbersGiveTheBounds) {
  ExpectParseError("threads: 300\n", 1, "threads", {"300", "[0, 256]"});
  ExpectParseError("seed: -1\n", 1, "seed", {">= 0"});
  ExpectParseError("split: {train_fraction: 1.5}\n", 1, "split.train_fraction", {"(0, 1)"});
  ExpectParseError("diffusion:\n  mu: [0.9,\n       1.2]\n", 3, "diffusion.mu[1]", {"(0, 1)"});
  ExpectParseError("tuning: {inner_folds: 1}\n", 1, "tuning.inner_folds", {"[2, 50]"});
}

TEST(ConfigLoader, BadChoicesListTheChoices) {
  ExpectParseError("calibration:\n  model: foo\n", 2, "calibration.model",
                   {"'foo'", "valid: dh, mdh, poe, cpc, mcpc, none"});
  ExpectParseError("split: {kind: bootstrap}", 1, "split.kind", {"repeated_random, kfold"});
  ExpectParseError("experiment: a/b\n", 1, "experiment", {"letters, digits"});
}

TEST(ConfigLoader, UnknownLearnerListsTheRegressors) {
  std::string all;
  for (const std::string& name : RegressorNames()) all += (all.empty() ? "" : ", ") + name;
  ExpectParseError("learners:\n  - {name: gbdt}\n  - {name: boost}\n", 3, "learners[1].name",
                   {"'boost'", all});
  ExpectParseError("learners:\n  - {C: 1}\n", 2, "learners[0]", {"missing required key 'name'"});
  ExpectParseError("learners:\n  - {name: svr}\n  - {name: svr}\n", 3, "learners[1]",
                   {"listed twice", "line 2", "label"});
}

// A choice dimension over a key of each declared type is accepted and decodes to that type
// (issue 33: diffusion.samples choices [0, -1] were refused as "expected an integer, got '0'").
TEST(ConfigLoader, ChoiceDimensionsOverEveryKeyType) {
  const ExperimentConfig c = Parse(
      "learners: [{name: gbdt}]\n"
      "tuning:\n  method: nlopt\n  space:\n"
      "    - {key: diffusion.samples, kind: choice, choices: [0, -1]}\n"
      "    - {key: learner.learning_rate, kind: choice, choices: [0.1, 1]}\n"
      "    - {key: calibration.map.enabled, kind: choice, choices: [false, true]}\n"
      "    - {key: diffusion.membership, kind: choice, choices: [normal, triangular]}\n"
      "    - {key: calibration.loss, kind: choice, choices: [none, 'huber:2']}\n");
  ASSERT_EQ(c.tuning.space.size(), 5u);
  const ParamMap low = SearchSpace(c.tuning.space).Decode({0, 0, 0, 0, 0});
  const PipelineConfig p = c.Pipeline(0, 0).With(low);
  EXPECT_EQ(p.diffusion.options.samples, 0);
  EXPECT_FALSE(p.calibration.map.enabled);
  const ParamMap high = SearchSpace(c.tuning.space).Decode({1, 1, 1, 1, 1});
  const PipelineConfig q = c.Pipeline(0, 0).With(high);
  EXPECT_EQ(q.diffusion.options.samples, -1);
  EXPECT_TRUE(q.calibration.map.enabled);
  EXPECT_EQ(q.diffusion.options.membership, "triangular");
  ExpectParseError("learners: [{name: gbdt}]\ntuning:\n  method: nlopt\n  space:\n"
                   "    - {key: diffusion.samples, kind: choice, choices: [0, x]}\n",
                   5, "tuning.space[0]", {"diffusion.samples = x"});
}

// The same learner twice under two labels (two settings compared on the same splits); a label
// must be unique (a label equal to another entry's name too); tuning.learners takes labels.
TEST(ConfigLoader, LearnerLabelsNameEntries) {
  const ExperimentConfig c = Parse(
      "learners:\n  - {name: svr}\n  - {name: svr, label: svr_wide, C: 10}\n"
      "tuning: {method: grid, learners: [svr_wide], grid: {learner.epsilon: [0.1, 0.2]}}\n");
  ASSERT_EQ(c.learners.size(), 2u);
  EXPECT_EQ(c.learners[0].Label(), "svr");
  EXPECT_EQ(c.learners[1].Label(), "svr_wide");
  EXPECT_EQ(c.learners[1].name, "svr");
  EXPECT_FALSE(c.TunesLearner(c.learners[0]));
  EXPECT_TRUE(c.TunesLearner(c.learners[1]));
  ExpectParseError("learners:\n  - {name: gbdt, label: a}\n  - {name: svr, label: a}\n", 3,
                   "learners[1]", {"'a' is listed twice"});
  ExpectParseError("learners:\n  - {name: gbdt, label: svr}\n  - {name: svr}\n", 3, "learners[1]",
                   {"'svr' is listed twice"});
  ExpectParseError("learners:\n  - {name: gbdt}\ntuning: {method: grid, learners: [other], grid: "
                   "{learner.max_depth: [1]}}\n",
                   3, "tuning.learners", {"'other' is not among the configured learners (gbdt)"});
}

TEST(ConfigLoader, BadLearnerParametersCarryTheEntrysLine) {
  ExpectParseError("seed: 1\nlearners:\n  - name: gbdt\n    max_depth: -1\n", 3, "learners[0]",
                   {"gbdt", "max_depth"});
  ExpectParseError("learners:\n  - {name: svr, gamma_typo: 1}\n", 2, "learners[0]", {"gamma_typo"});
  ExpectParseError("learners:\n  - {name: svr, C: [1, 2]}\n", 2, "learners[0].C",
                   {"expected a single value"});
}

TEST(ConfigLoader, LossIsCheckedByParseLossSpec) {
  ExpectParseError("calibration:\n  loss: huber:-1\n", 2, "calibration.loss",
                   {"not a positive number"});
  ExpectParseError("calibration: {loss: tukey}\n", 1, "calibration.loss", {"unknown kind"});
}

TEST(ConfigLoader, YamlSyntaxErrorsAndMissingFilesAreInputErrors) {
  ExpectParseError("seed: 0\nsplit: [1, 2\nthreads: 1\n", 3, "", {"YAML syntax error"});
  ExpectParseError("- 1\n- 2\n", 1, "", {"expected a map"});
  ExpectInputError([] { LoadExperimentConfig("/nonexistent/idcal.yaml"); }, 0, "", {"cannot open"},
                   "/nonexistent/idcal.yaml");
}

TEST(ConfigLoader, ChecksAcrossKeys) {
  ExpectParseError("split:\n  kind: holdout\n", 2, "split.kind", {"needs data.test"});
  ExpectParseError("learners: [{name: gbdt}]\ntuning:\n  learners: [svr]\n", 3, "tuning.learners",
                   {"'svr' is not among the configured learners (gbdt)"});
  ExpectParseError("tuning:\n  method: grid\n", 2, "tuning.method", {"non-empty tuning.grid"});
  ExpectParseError("tuning:\n  method: grid\n  grid: {learner.nonsense: [1]}\n", 3,
                   "tuning.grid.learner.nonsense", {"value 1", "nonsense"});
  ExpectParseError("tuning:\n  method: grid\n  grid:\n    learner.max_depth: [2, -3]\n", 4,
                   "tuning.grid.learner.max_depth", {"value -3"});
  ExpectParseError("tuning:\n  method: grid\n  grid: {diffusion.mu: [2.0]}\n", 3,
                   "tuning.grid.diffusion.mu", {"(0, 1)"});
  ExpectParseError("tuning:\n  grid: {foo: [1]}\n", 2, "tuning.grid.foo",
                   {"unknown key 'foo' (valid: data, calibration, residuals, diffusion, learner"});
  ExpectParseError("tuning:\n  grid: {learner.max_depth: [[1]]}\n", 2,
                   "tuning.grid.learner.max_depth", {"expected a single value"});
  ExpectParseError("learners: []\ntuning: {method: grid, grid: {learner.max_depth: [1]}}\n", 2,
                   "tuning.method", {"at least one learner"});
  ExpectParseError(
      "tuning:\n  method: nlopt\n  space:\n    - {key: learner.learning_rate, lower: 0.1, upper: "
      "5}\n",
      4, "tuning.space[0]", {"learning_rate = 5"});
  ExpectParseError("tuning:\n  space:\n    - {key: learner.C, kind: choice}\n", 3,
                   "tuning.space[0]", {"needs `choices`"});
  ExpectParseError("tuning: {method: nlopt, per_axis: true, space: [{key: learner.C}]}\n", 1,
                   "tuning.per_axis", {"needs method 'grid'"});
  ExpectParseError("tuning:\n  algorithm: GD_STOGO\n", 2, "tuning.algorithm", {"derivative-free"});
}

TEST(ConfigLoader, OverridesReplaceOrCreateKeysBeforeValidation) {
  const std::string base = "experiment: base\nlearners:\n  - {name: gbdt}\n  - {name: svr}\n";
  const ExperimentConfig c = Parse(base, {{"data.test", "other.csv"},
                                          {"diffusion.mu", "[0.98]"},
                                          {"learners", "[{name: svr, C: 2.0}]"},
                                          {"seed", "3"},
                                          {"seed", "4"},
                                          {"tuning.grid.learner.C", "[1, 2]"}});
  EXPECT_EQ(c.data.test, "other.csv");
  EXPECT_EQ(c.data.train, ExperimentConfig().data.train);  // siblings keep their defaults
  EXPECT_EQ(c.diffusion.options.mu, std::vector<double>({0.98}));
  ASSERT_EQ(c.learners.size(), 1u);
  EXPECT_EQ(c.learners[0].name, "svr");
  EXPECT_EQ(*c.learners[0].params.Find("C"), ParamValue(2.0));
  EXPECT_EQ(c.seed, 4u);  // the last override wins
  ASSERT_EQ(c.tuning.grid.size(), 1u);
  EXPECT_EQ(c.tuning.grid[0].first, "learner.C");
  // A key added to a section of the file keeps the section's other keys.
  const ExperimentConfig added = Parse("data: {train: x.csv}\n", {{"data.test", "y.csv"}});
  EXPECT_EQ(added.data.train, "x.csv");
  EXPECT_EQ(added.data.test, "y.csv");
  // A section given as a scalar in the file is replaced by the override's map.
  EXPECT_EQ(Parse("split: 3\n", {{"split.kind", "kfold"}}).split.kind, SplitKind::kKFold);
  // An override may make an invalid file valid.
  EXPECT_EQ(Parse("threads: 999\n", {{"threads", "4"}}).threads, 4);
  // data.test back to null.
  EXPECT_TRUE(Parse("data: {test: x.csv}\n", {{"data.test", "null"}}).data.test.empty());
}

TEST(ConfigLoader, OverrideErrorsNameTheOverride) {
  ExpectInputError(
      [] {
        Parse("", {{"foo.bar", "1"}});
      },
      0, "--set foo.bar", {"unknown key 'foo.bar'", "valid: experiment, seed", "diffusion.mu"});
  ExpectInputError(
      [] {
        Parse("threads: 2\n", {{"threads", "999"}});
      },
      0, "--set threads", {"[0, 256]"});
  ExpectInputError(
      [] {
        Parse("", {{"learners", "[{name: svr, C: -1}]"}});
      },
      0, "--set learners", {"learners[0]: ", "'C'"});
  ExpectInputError(
      [] {
        Parse("", {{"split", "{kindd: 1}"}});
      },
      0, "--set split", {"split.kindd", "unknown key"});
  ExpectInputError(
      [] {
        Parse("", {{"diffusion.mu", "[0.9"}});
      },
      0, "--set diffusion.mu", {"YAML syntax error"});
}

TEST(ConfigLoader, AblationAxesAreCheckedAsOverrides) {
  const ExperimentConfig c = Parse(
      "ablation:\n  diffusion.samples: [0, 20]\n  learners: [[{name: svr}], [{name: mlp}]]\n");
  ASSERT_EQ(c.ablation.axes.size(), 2u);
  EXPECT_EQ(c.ablation.learner, "gbdt");
  EXPECT_EQ(c.ablation.axes[1].first, "learners");
  EXPECT_EQ(Texts(c.ablation.axes[1].second),
            std::vector<std::string>({"[{name: svr}]", "[{name: mlp}]"}));
  // A whole section may be an axis.
  EXPECT_EQ(Texts(Parse("ablation: {diffusion: [{mu: 0.9}, {skew: none}]}").ablation.axes[0].second)[1],
            "{skew: none}");
  // Quoted strings stay strings in the kept text.
  EXPECT_EQ(Texts(Parse("ablation: {calibration.robot: ['ur5']}").ablation.axes[0].second)[0],
            "\"ur5\"");
  // The cells: every combination, each a whole config.
  const std::vector<AblationCell> cells = AblationCells(c);
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[1].settings[1].path, "learners");
  EXPECT_EQ(cells[1].config.learners[0].name, "mlp");
  EXPECT_EQ(cells[2].config.diffusion.options.samples, 20);
  EXPECT_TRUE(cells[0].config.ablation.axes.empty());

  ExpectParseError("ablation:\n  foo.bar: [1]\n", 2, "ablation.foo.bar",
                   {"unknown ablation axis 'foo.bar'"});
  ExpectParseError("ablation:\n  learner: gbdt\n  diffusion.mu: [[0.97], [1.5]]\n", 3,
                   "ablation.diffusion.mu", {"value [1.5]", "diffusion.mu[0]", "(0, 1)"});
  ExpectParseError("ablation:\n  diffusion.samples: 20\n", 2, "ablation.diffusion.samples",
                   {"expected a list"});
  ExpectParseError("ablation:\n  ablation.learner: [svr]\n", 2, "ablation.ablation.learner",
                   {"unknown ablation axis"});
  ExpectParseError("ablation:\n  learners[].name: [svr]\n", 2, "ablation.learners[].name",
                   {"unknown ablation axis"});
  ExpectParseError("ablation: {learner: foo}\n", 1, "ablation.learner", {"valid: gbdt"});
  // Axis values are checked with the rest of the file: samples over the bounds fail.
  ExpectParseError("ablation:\n  diffusion.samples: [0, -5]\n", 2, "ablation.diffusion.samples",
                   {"value -5", "[-1, 1000000]"});
}

// An axis that a cell would not apply is refused, naming it (issue 30: a grid over data.train,
// split.train_size, split.kind or seed used to give every cell the same result).
TEST(ConfigLoader, AblationAxesACellWouldNotApplyAreRefused) {
  ExpectParseError("ablation:\n  data.train: [a.csv, b.csv]\n", 2, "ablation.data.train",
                   {"not an ablation axis", "primary study's data and splits", "--set data.train"});
  ExpectParseError("ablation:\n  split.train_size: [20, 30]\n", 2, "ablation.split.train_size",
                   {"not an ablation axis"});
  ExpectParseError("ablation:\n  split: [{kind: kfold}, {kind: loo}]\n", 2, "ablation.split",
                   {"not an ablation axis"});
  ExpectParseError("ablation:\n  seed: [1, 2]\n", 2, "ablation.seed", {"not an ablation axis"});
  ExpectParseError("ablation:\n  threads: [1, 2]\n", 2, "ablation.threads", {"speed"});
  ExpectParseError("ablation:\n  outputs.figures: [true, false]\n", 2, "ablation.outputs.figures",
                   {"not a key of the pipeline"});
  ExpectParseError("ablation:\n  tuning.inner_folds: [3, 4]\n", 2, "ablation.tuning.inner_folds",
                   {"ablation.tuned: true"});
}

// Candidate YAML values of a declared field other than its current one, for the axis walk below.
std::vector<std::string> CandidateValues(const DescribedField& field,
                                         const std::vector<DescribedField>& all) {
  static const std::map<std::string, std::vector<std::string>> kExplicit = {
      {"calibration.terms", {"[{kind: compliance, joints: [2, 3]}]"}},
      {"calibration.selection.candidates", {"[{kind: compliance, joints: [2, 3]}]"}},
      {"calibration.robot", {"ur5"}},
      {"calibration.base_link", {"world"}},
      {"calibration.tip_link", {"wrist_3_link"}},
      {"calibration.loss", {"huber:1.0"}},
      {"calibration.fix", {"[base_tx]"}},
      {"tuning.local_algorithm", {"LN_SBPLX"}},
      {"calibration.tool_point", {"[0, 0, 100]"}},
      {"learners", {"[{name: gbdt, max_depth: 2}]"}},
      {"tuning.grid", {"{learner.max_depth: [4, 5]}"}},
      {"tuning.space", {"[{key: learner.max_depth, kind: integer, lower: 2, upper: 4}]"}},
      {"tuning.algorithm", {"GN_CRS2_LM"}},
      {"tuning.learners", {"[gbdt]"}},
  };
  const auto it = kExplicit.find(field.path);
  if (it != kExplicit.end()) return it->second;
  const FieldSpec& s = field.spec;
  std::vector<std::string> out;
  switch (s.kind) {
    case FieldKind::kBool:
      out = {field.default_text == "true" ? "false" : "true"};
      break;
    case FieldKind::kInt:
      out = {"1", "2", "3", "7", "10", "0", "-1", "50"};
      break;
    case FieldKind::kDouble:
      out = {"0.5", "0.25", "0.9", "2.0", "1e-3", "10.0", "0.0", "100.0"};
      break;
    case FieldKind::kChoice:
      out = s.choices;
      break;
    case FieldKind::kNumberList:
      out = {"[0.5]", "[0.9, 0.8]", "[1, 2]", "[0.01, 0.1]"};
      break;
    case FieldKind::kIntList:
      out = {"[2]", "[2, 3]", "[1, 2, 3]"};
      break;
    case FieldKind::kNameList:
      for (const std::string& c : s.choices) out.push_back("[" + c + "]");
      break;
    case FieldKind::kSection:
      for (const DescribedField& child : all) {  // one direct child field set in a map
        const std::string prefix = field.path + ".";
        if (child.path.rfind(prefix, 0) != 0) continue;
        const std::string name = child.path.substr(prefix.size());
        if (name.find_first_of(".[<") != std::string::npos) continue;
        for (const std::string& v : CandidateValues(child, all)) {
          out.push_back("{" + name + ": " + v + "}");
        }
      }
      break;
    default:
      break;
  }
  return out;
}

// Every key an ablation accepts changes what its cells run (the pipeline or, for a tuned
// ablation, the tuning options): the test walks every declared key, and a key the ablation
// refuses is refused naming the axis.
TEST(ConfigLoader, EveryAcceptedAblationAxisChangesWhatItsCellsRun) {
  // The keys that act only beside another key get that key in their base config.
  const std::string kGrid = "tuning: {method: grid, grid: {learner.max_depth: [2, 3]}}\n";
  const std::string kUrdfRobot = "calibration: {robot: " + std::string(IDCAL_SOURCE_DIR) +
                                 "/tests/data_files/urdf/ur10.urdf}\n";
  const std::map<std::string, std::string> kBaseFor = {
      {"calibration.base_link", kUrdfRobot + kGrid},
      {"calibration.tip_link", kUrdfRobot + kGrid},
      {"tuning.local_algorithm",
       "tuning: {method: nlopt, local_evaluations: 5, space: [{key: learner.max_depth, kind: "
       "integer, lower: 2, upper: 4}]}\n"},
  };
  const auto fingerprint = [](const ExperimentConfig& config, const ExperimentConfig& cell) {
    AblationCellSetup setup = AblationSetup(config, cell);
    return ToJsonText(setup.pipeline.ToTree(), 0) + ToJsonText(WriteTree(FieldsOf(&setup.tuning)), 0);
  };
  const std::vector<DescribedField> fields = DescribeObject(ExperimentConfig());
  int accepted = 0, refused = 0;
  for (const DescribedField& field : fields) {
    if (!IsOverridableKey(field.path) || field.path.rfind("ablation", 0) == 0) continue;
    const std::string axis = "ablation: {learner: gbdt, tuned: true, \"" + field.path + "\": [";
    if (!AblationAxisRefusal(field.path, /*tuned=*/true).empty()) {
      ++refused;
      ExpectInputError([&] { Parse(axis + "null]}\n"); }, 1, "ablation." + field.path,
                       {"not an ablation axis"});
      continue;
    }
    ++accepted;
    const auto extra = kBaseFor.find(field.path);
    const std::string base = "learners: [{name: gbdt}]\n" +
                             (extra != kBaseFor.end() ? extra->second : kGrid);
    const ExperimentConfig plain = Parse(base);
    const std::string reference = fingerprint(plain, plain);
    std::string changed;
    for (const std::string& value : CandidateValues(field, fields)) {
      try {
        const ExperimentConfig config = Parse(base + axis + value + "]}\n");
        const std::vector<AblationCell> cells = AblationCells(config);
        if (cells.size() == 1 && fingerprint(config, cells[0].config) != reference) {
          changed = value;
          break;
        }
      } catch (const InputError&) {
        // not a valid value of this key here: try the next candidate
      }
    }
    EXPECT_FALSE(changed.empty())
        << "no value of the ablation axis '" << field.path
        << "' changes the pipeline or tuning its cells run: apply it or refuse it "
           "(AblationAxisRefusal)";
  }
  EXPECT_GT(accepted, 60);
  EXPECT_GT(refused, 20);
}

// Every field of two configs (but the source file) must agree: every field is in the resolved
// text, so equal texts (after the comment line) mean equal configs.
void ExpectSameConfig(const ExperimentConfig& a, const ExperimentConfig& b) {
  const std::string ta = ResolvedConfigYaml(a), tb = ResolvedConfigYaml(b);
  EXPECT_EQ(ta.substr(ta.find('\n')), tb.substr(tb.find('\n')));
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.diffusion.options.mu, b.diffusion.options.mu);
  ASSERT_EQ(a.learners.size(), b.learners.size());
  for (size_t i = 0; i < a.learners.size(); ++i) {
    EXPECT_EQ(a.learners[i].params, b.learners[i].params);
  }
  EXPECT_EQ(a.tuning.Grid().Points().size(), b.tuning.Grid().Points().size());
}

TEST(ConfigLoader, ResolvedYamlReadsBackToTheSameConfig) {
  for (const std::string& yaml :
       {std::string(), std::string(kFullConfig),
        std::string("experiment: '1.5'\ndata: {train: 'true'}\n"
                    "learners: [{name: gbdt, loss: huber, learning_rate: 1.0, n_estimators: 10}]\n"
                    "diffusion: {mu: [0.5, 0.123456789012345]}\n"
                    "ablation: {calibration.robot: ['ur5', ur10], diffusion.mu: [0.5]}\n")}) {
    const ExperimentConfig config = Parse(yaml);
    const std::string resolved = ResolvedConfigYaml(config);
    const ExperimentConfig again = ParseExperimentConfig(resolved, "resolved.yaml");
    ExpectSameConfig(config, again);
    EXPECT_EQ(again.learners.size(), config.learners.size());
    EXPECT_EQ(again.diffusion.options.mu, config.diffusion.options.mu);
  }
  const std::string resolved = ResolvedConfigYaml(Parse(""));
  EXPECT_NE(resolved.find("test: null"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("learners:\n  - {name: gbdt, label: null, features: [q]"), std::string::npos)
      << resolved;
}

TEST(ConfigLoader, DescriptionsMentionEveryKeyAndLearner) {
  const std::string text = DescribeConfigKeys();
  const std::string markdown = ConfigKeysMarkdown();
  const std::vector<std::string> paths = ConfigKeyPaths();
  EXPECT_GT(paths.size(), 50u);
  for (const std::string& path : paths) {
    EXPECT_NE(text.find(path), std::string::npos) << path;
    EXPECT_NE(markdown.find("`" + path + "`"), std::string::npos) << path;
  }
  for (const std::string& name : RegressorNames()) {
    EXPECT_NE(text.find("learner " + name + ":"), std::string::npos) << name;
    EXPECT_NE(markdown.find("### `" + name + "`"), std::string::npos) << name;
    for (const DescribedField& field : DescribeRegressor(name)) {
      EXPECT_NE(markdown.find("| `" + field.path + "` |"), std::string::npos) << field.path;
    }
  }
  EXPECT_NE(text.find("[0, 256]"), std::string::npos);
  EXPECT_EQ(markdown.rfind("# Experiment configuration\n", 0), 0u);
  // Every feature of the registry (issue 33: joint_sum_trig and gravity_torques were missing).
  for (const std::string& feature : FeatureTransformNames()) {
    EXPECT_NE(text.find(feature + " ("), std::string::npos) << feature;
    // (Markdown escapes the <> of extra:<column>.)
    const std::string plain = feature.substr(0, feature.find('<'));
    EXPECT_NE(markdown.find(plain), std::string::npos) << feature;
  }
}

TEST(ConfigLoader, DirectoriesEmptyFilesAndDotNamesAreRefused) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("idcal_config_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ExpectInputError([&] { LoadExperimentConfig(dir.string()); }, 0, "", {"is a directory"},
                   dir.string());
  const std::string empty = (dir / "empty.yaml").string();
  std::ofstream(empty) << "# only a comment\n";
  ExpectInputError([&] { LoadExperimentConfig(empty); }, 0, "", {"empty"}, empty);
  std::filesystem::remove_all(dir);
  for (const char* name : {"..", ".", ".hidden"}) {
    ExpectInputError([&] { Parse("", {{"experiment", name}}); }, 0, "--set experiment",
                     {"may not be '.' or '..'"});
  }
}

TEST(ConfigLoader, ShippedConfigsLoad) {
  const std::filesystem::path dir = std::filesystem::path(IDCAL_SOURCE_DIR) / "configs";
  int count = 0;
  for (const auto& file : std::filesystem::directory_iterator(dir)) {
    if (file.path().extension() != ".yaml") continue;
    ++count;
    EXPECT_NO_THROW(LoadExperimentConfig(file.path().string())) << file.path();
  }
  EXPECT_GT(count, 0);
}

}  // namespace
}  // namespace idcal
