#pragma once

// A model made of instances of models coupled by terms (a network file, docs/networks.md), as
// the coupling analysis sees through it: where each instance sits in the composite state, the
// coupling terms one by one, and each instance as a model of its own.

#include <memory>
#include <string>
#include <vector>

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

// The network parameter every coupling term is multiplied by (default 1): the strength the weak
// coupling theory expands in.
inline constexpr const char* kCouplingScale = "coupling_scale";

struct NetworkInstance {
  std::string name;   // "hip": its states are "hip.U1", ...
  std::string model;  // the model it is an instance of
  int first_state = 0, num_states = 0;
  int first_parameter = 0, num_parameters = 0;
  int first_choice = 0, num_choices = 0;
  PhaseReference phase;  // its own phase reference, in the composite's surfaces and walls
};

// One coupling term G: added to the derivative of `target_state` (a state of instance `driven`),
// it reads the states of `driven` and of one other instance, `driver`. It is smooth except
// where one of `surfaces` (the composite's) changes sign.
struct CouplingTermInfo {
  std::string name;
  std::string doc;
  std::string where;  // "file:line:column" of its expression
  int target_state = -1;
  int driven = -1;
  int driver = -1;
  std::vector<int> surfaces;
};

class NetworkView {
 public:
  virtual ~NetworkView() = default;
  virtual const std::vector<NetworkInstance>& instances() const = 0;
  virtual const std::vector<CouplingTermInfo>& couplings() const = 0;
  // Instance i as a model of its own, with the parameters and choices `composite` has for it.
  virtual std::unique_ptr<HybridModel> Alone(int i, const HybridModel& composite) const = 0;
  // Coupling term k's value at the composite state x, with the composite's parameters p and the
  // sides of its surfaces from d.
  virtual double Coupling(int k, const DiscreteState& d, const double* x, const double* p) const = 0;
  // What term k computes, at `composite`'s parameter values and choices: a text two terms share
  // only when they are the same function of their driven and driving instances' states (their
  // interaction functions are then one, given the same instance cycles); "" if not known.
  virtual std::string TermKey(int /*k*/, const HybridModel& /*composite*/) const { return ""; }
};

}  // namespace nsprc
