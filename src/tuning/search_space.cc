#include "idcal/tuning/search_space.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "idcal/core/config_node.h"
#include "idcal/core/error.h"

namespace idcal {

SearchSpace::SearchSpace(std::vector<SearchDimension> dimensions)
    : dimensions_(std::move(dimensions)) {}

const EnumNames<SearchDimension::Kind>& SearchDimensionKindNames() {
  static const EnumNames<SearchDimension::Kind> names = {
      {SearchDimension::Kind::kContinuous, "continuous"},
      {SearchDimension::Kind::kInteger, "integer"},
      {SearchDimension::Kind::kChoice, "choice"}};
  return names;
}

void SearchDimension::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("key", "tuned key: a key of the pipeline (learner.<parameter>, diffusion.mu, "
                        "diffusion.samples, diffusion.membership, calibration.loss, ...)")
               .Required(),
           &name);
  VisitEnum(v, Field("kind", "dimension kind"), SearchDimensionKindNames(), &kind);
  v->Visit(Field("lower", "continuous, integer: lower bound"), &lower);
  v->Visit(Field("upper", "continuous, integer: upper bound (>= lower)"), &upper);
  v->Visit(Field("log", "search log(value) uniformly (lower > 0)"), &log_scale);
  v->Visit(Field("choices", "choice: the values"), &choices);
}

std::string SearchDimension::Check() const {
  if (name.empty()) return "a dimension has no key";
  if (kind == Kind::kChoice) return choices.empty() ? "a choice dimension needs `choices`" : "";
  if (!(std::isfinite(lower) && std::isfinite(upper) && lower <= upper)) {
    return "needs finite bounds with lower <= upper";
  }
  if (log_scale && !(lower > 0)) return "a log scale needs lower > 0";
  return "";
}

void SearchSpace::Validate() const {
  if (dimensions_.empty()) throw InputError("search space: no dimension to search");
  std::set<std::string> names;
  for (const SearchDimension& d : dimensions_) {
    const std::string where = "search space: dimension '" + d.name + "'";
    if (!names.insert(d.name).second) throw InputError(where + " appears twice");
    const std::string problem = d.Check();
    if (!problem.empty()) throw InputError(where + ": " + problem);
  }
}

ParamValue ChoiceValue(const std::string& text) {
  ParamValue value;
  std::string error;
  if (!ConfigNode::Scalar(text).ToParam(&value, &error)) value = text;
  return value;
}

ParamMap SearchSpace::Decode(const std::vector<double>& unit) const {
  if (unit.size() != dimensions_.size()) {
    throw std::invalid_argument("SearchSpace::Decode: " + std::to_string(unit.size()) +
                                " coordinates for " + std::to_string(dimensions_.size()) +
                                " dimensions");
  }
  ParamMap params;
  for (size_t k = 0; k < dimensions_.size(); ++k) {
    const SearchDimension& d = dimensions_[k];
    const double u = std::min(1.0, std::max(0.0, unit[k]));
    if (d.kind == SearchDimension::Kind::kChoice) {
      const size_t n = d.choices.size();
      params.Set(d.name, ChoiceValue(d.choices[std::min(n - 1, static_cast<size_t>(u * n))]));
      continue;
    }
    double value = d.log_scale
                       ? std::exp(std::log(d.lower) + u * (std::log(d.upper) - std::log(d.lower)))
                       : d.lower + u * (d.upper - d.lower);
    value = std::min(d.upper, std::max(d.lower, value));
    if (d.kind == SearchDimension::Kind::kInteger) {
      params.Set(d.name, static_cast<long long>(std::llround(value)));
    } else {
      params.Set(d.name, value);
    }
  }
  return params;
}

ParamGrid& ParamGrid::Add(const std::string& name, std::vector<ParamValue> values) {
  if (values.empty()) throw InputError("grid: axis '" + name + "' has no values");
  for (const auto& axis : axes_) {
    if (axis.first == name) throw InputError("grid: axis '" + name + "' appears twice");
  }
  axes_.emplace_back(name, std::move(values));
  return *this;
}

long long ParamGrid::NumPoints() const {
  if (axes_.empty()) return 0;
  long long n = 1;
  for (const auto& axis : axes_) n *= static_cast<long long>(axis.second.size());
  return n;
}

std::vector<ParamMap> ParamGrid::Points() const {
  std::vector<ParamMap> points;
  const long long n = NumPoints();
  for (long long index = 0; index < n; ++index) {
    ParamMap point;
    long long rest = index;
    for (size_t a = axes_.size(); a-- > 0;) {
      const auto& values = axes_[a].second;
      point.Set(axes_[a].first, values[rest % static_cast<long long>(values.size())]);
      rest /= static_cast<long long>(values.size());
    }
    points.push_back(point);
  }
  return points;
}

JsonValue ToJson(const ParamMap& params) {
  JsonValue out = JsonValue::Object();
  for (const auto& item : params.values()) {
    const ParamValue& v = item.second;
    if (const bool* b = std::get_if<bool>(&v)) out.Set(item.first, *b);
    else if (const long long* i = std::get_if<long long>(&v)) out.Set(item.first, *i);
    else if (const double* d = std::get_if<double>(&v)) out.Set(item.first, *d);
    else out.Set(item.first, std::get<std::string>(v));
  }
  return out;
}

JsonValue ToJson(const TuningSummary& summary) {
  JsonValue out = JsonValue::Object();
  out.Set("method", summary.method);
  out.Set("message", summary.message);
  out.Set("seconds", summary.seconds);
  out.Set("evaluations_count", static_cast<long long>(summary.evaluations.size()));
  if (summary.HasBest()) {
    JsonValue best = JsonValue::Object();
    best.Set("params", ToJson(summary.best_params));
    best.Set("score", summary.best_score);
    best.Set("index", summary.best_index);
    out.Set("best", best);
  } else {
    out.Set("best", JsonValue());
  }
  JsonValue list = JsonValue::Array();
  for (const TuningEvaluation& e : summary.evaluations) {
    JsonValue item = JsonValue::Object();
    item.Set("params", ToJson(e.params));
    item.Set("score", e.ok ? JsonValue(e.score) : JsonValue());
    item.Set("ok", e.ok);
    if (!e.ok) item.Set("error", e.error);
    item.Set("stage", e.stage);
    item.Set("seconds", e.seconds);
    list.Push(item);
  }
  out.Set("evaluations", list);
  return out;
}

}  // namespace idcal
