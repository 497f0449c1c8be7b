#include "nsprc/model/hybrid_model.h"

#include <stdexcept>

#include <cmath>
#include <string>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

std::string Quote(std::string_view s) { return QuoteInput(s); }

std::string KnownNames(const ModelSpec& spec) {
  std::string names;
  for (const auto& p : spec.parameters) names += (names.empty() ? "" : ", ") + p.name;
  for (const auto& c : spec.choices) names += (names.empty() ? "" : ", ") + c.name;
  return names;
}

}  // namespace

HybridModel::HybridModel(ModelSpec spec) : spec_(std::move(spec)) {
  spec_.Validate();
  parameters_.resize(num_parameters());
  for (int i = 0; i < num_parameters(); ++i) parameters_[i] = spec_.parameters[i].value;
  for (const auto& c : spec_.choices) choices_.push_back(c.value);
}

double HybridModel::parameter(std::string_view name) const {
  const int i = spec_.ParameterIndex(name);
  if (i < 0) throw InputError("unknown parameter " + Quote(name) + " of model " + Quote(spec_.name));
  return parameters_[i];
}

void HybridModel::SetParameter(std::string_view name, double value) {
  const int i = spec_.ParameterIndex(name);
  if (i < 0) {
    throw InputError("unknown parameter " + Quote(name) + " of model " + Quote(spec_.name) +
                     " (known: " + KnownNames(spec_) + ")");
  }
  if (!std::isfinite(value)) {
    throw InputError("parameter " + Quote(name) + " must be finite, got " + FormatNumber(value));
  }
  const auto domain = spec_.parameters[i].domain;
  if (domain == ParameterDomain::kPositive && !(value > 0)) {
    throw InputError("parameter " + Quote(name) + " must be positive, got " + FormatNumber(value));
  }
  if (domain == ParameterDomain::kNonNegative && !(value >= 0)) {
    throw InputError("parameter " + Quote(name) + " must be non-negative, got " +
                     FormatNumber(value));
  }
  parameters_[i] = value;
  ++parameter_version_;
}

std::string HybridModel::choice(std::string_view name) const {
  const int i = spec_.ChoiceIndex(name);
  if (i < 0) throw InputError("unknown choice " + Quote(name) + " of model " + Quote(spec_.name));
  return spec_.choices[i].values[choices_[i]];
}

void HybridModel::SetChoice(std::string_view name, std::string_view value) {
  const int i = spec_.ChoiceIndex(name);
  if (i < 0) throw InputError("unknown choice " + Quote(name) + " of model " + Quote(spec_.name));
  const auto& values = spec_.choices[i].values;
  for (size_t v = 0; v < values.size(); ++v) {
    if (values[v] == value) {
      choices_[i] = static_cast<int>(v);
      ++parameter_version_;
      return;
    }
  }
  std::string allowed;
  for (const auto& v : values) allowed += (allowed.empty() ? "" : "|") + v;
  throw InputError("choice " + Quote(name) + " cannot be " + Quote(value) + " (allowed: " + allowed +
                   ")");
}

void HybridModel::SetFromText(std::string_view name, std::string_view text) {
  if (spec_.ChoiceIndex(name) >= 0) {
    SetChoice(name, text);
    return;
  }
  if (spec_.ParameterIndex(name) < 0) {
    throw InputError("unknown parameter " + Quote(name) + " of model " + Quote(spec_.name) +
                     " (known: " + KnownNames(spec_) + ")");
  }
  // inf and nan read as numbers, so that SetParameter's finiteness check names the problem.
  const ReadNumberResult number = ReadNumber(text);
  if (number.outcome == ReadNumberResult::kOutOfRange) {
    throw InputError("parameter " + Quote(name) + ": " + Quote(text) +
                     " is out of the range of a double");
  }
  if (number.outcome != ReadNumberResult::kOk) {
    throw InputError("parameter " + Quote(name) + ": " + Quote(text) + " is not a number");
  }
  SetParameter(name, number.value);
}

Vector HybridModel::InitialState() const {
  return Eigen::Map<const Vector>(spec_.initial_state.data(), num_states());
}

namespace {
[[noreturn]] void NoReset(const HybridModel& model, int k) {
  throw std::logic_error("model '" + model.name() + "' has no reset map for surface " +
                         std::to_string(k));
}
}  // namespace

void HybridModel::Surfaces(const DiscreteState& d, const double* x, double* g) const {
  for (int k = 0; k < num_surfaces(); ++k) g[k] = Surface(k, d, x);
}

void HybridModel::FreeFieldRows(const DiscreteState& d, const double* x, const std::vector<int>& rows,
                                double* values) const {
  thread_local Vector f;
  f.resize(num_states());
  FreeField(d, x, f.data());
  for (size_t i = 0; i < rows.size(); ++i) values[i] = f[rows[i]];
}

void HybridModel::Reset(int k, const DiscreteState&, const double*, double*) const {
  NoReset(*this, k);
}
void HybridModel::ResetJacobian(int k, const DiscreteState&, const double*, double*) const {
  NoReset(*this, k);
}
void HybridModel::ResetParameterJacobian(int k, const DiscreteState&, const double*,
                                         double*) const {
  NoReset(*this, k);
}

DiscreteState HybridModel::DiscreteAt(const Vector& x) const {
  DiscreteState d;
  d.choice = choices_;
  d.side.assign(num_surfaces(), 1);
  d.sliding.assign(num_walls(), 0);
  for (int k = 0; k < num_surfaces(); ++k) {
    d.side[k] = Surface(k, d, x.data()) >= 0 ? 1 : -1;
  }
  return d;
}

}  // namespace nsprc
