// What a tuner searches: named dimensions (continuous, integer, categorical) over the keys of a
// ParamMap, the grid of a grid search, and the record of every evaluation.
#ifndef IDCAL_TUNING_SEARCH_SPACE_H_
#define IDCAL_TUNING_SEARCH_SPACE_H_

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "idcal/core/fields.h"
#include "idcal/core/json_writer.h"
#include "idcal/core/params.h"

namespace idcal {

struct SearchDimension {
  enum class Kind { kContinuous, kInteger, kChoice };
  // The key the objective reads, e.g. "learner.learning_rate" or "diffusion.samples".
  std::string name;
  Kind kind = Kind::kContinuous;
  double lower = 0, upper = 1;  // inclusive; kInteger rounds to the nearest integer
  bool log_scale = false;       // search log(value) uniformly (lower > 0)
  std::vector<std::string> choices;  // kChoice

  // The keys of one tuning.space entry: key, kind, lower, upper, log, choices.
  void DeclareFields(FieldVisitor* v);
  // "" or what is wrong with the entry (bounds, a log scale with lower <= 0, no choices).
  std::string Check() const;
};
const EnumNames<SearchDimension::Kind>& SearchDimensionKindNames();

// A choice's value typed as its YAML scalar would be: "0" an integer, "0.5" a number, "true" a
// bool, anything else the text (so a choice over an integer, number, bool or name key works).
ParamValue ChoiceValue(const std::string& text);

// A point u of the unit cube [0, 1]^n maps to parameter values:
//   continuous  lower + u (upper - lower), or exp(log lower + u (log upper - log lower))
//   integer     the continuous value rounded to the nearest integer (ties away from zero)
//   choice      choices[min(floor(u k), k - 1)]
class SearchSpace {
 public:
  SearchSpace() = default;
  explicit SearchSpace(std::vector<SearchDimension> dimensions);

  const std::vector<SearchDimension>& dimensions() const { return dimensions_; }
  int size() const { return static_cast<int>(dimensions_.size()); }
  // Throws InputError naming the dimension on empty names, duplicates, bad bounds, a log scale
  // with lower <= 0, or a choice dimension without choices.
  void Validate() const;
  ParamMap Decode(const std::vector<double>& unit) const;

 private:
  std::vector<SearchDimension> dimensions_;
};

// The Cartesian product of value lists, enumerated with the LAST axis varying fastest.
class ParamGrid {
 public:
  ParamGrid& Add(const std::string& name, std::vector<ParamValue> values);
  std::vector<ParamMap> Points() const;
  long long NumPoints() const;
  const std::vector<std::pair<std::string, std::vector<ParamValue>>>& axes() const { return axes_; }

 private:
  std::vector<std::pair<std::string, std::vector<ParamValue>>> axes_;
};

// The objective: lower is better (e.g. a CV mean squared error). It may throw; a tuner records
// the message and scores that point +infinity.
using TuningObjective = std::function<double(const ParamMap&)>;

struct TuningEvaluation {
  ParamMap params;
  double score = 0;
  bool ok = true;
  std::string error;  // what the objective threw, when !ok
  double seconds = 0;
  std::string stage;  // "grid", "global", "local"
};

struct TuningSummary {
  std::string method;  // "grid" or the NLopt algorithm names
  std::vector<TuningEvaluation> evaluations;  // in evaluation order
  int best_index = -1;  // into evaluations; -1 when nothing succeeded
  ParamMap best_params;
  double best_score = 0;
  double seconds = 0;
  std::string message;  // how the search ended

  bool HasBest() const { return best_index >= 0; }
};

// {"method", "best": {...params, "score"}, "evaluations": [{params..., score, ok, error, stage}]}
JsonValue ToJson(const TuningSummary& summary);
JsonValue ToJson(const ParamMap& params);

}  // namespace idcal

#endif  // IDCAL_TUNING_SEARCH_SPACE_H_
