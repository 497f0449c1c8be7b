#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "nsprc/model/discrete_state.h"
#include "nsprc/model/model_spec.h"

namespace nsprc {

class NetworkView;

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;

// A hybrid model instance: its spec, current parameter values and choices, and numeric evaluation
// of the free vector field, its exact derivatives, the switching surfaces and the hard walls.
// Evaluation is const and thread-safe; models are written against AutoDiffModel<Equations>,
// which implements the virtual functions by automatic differentiation.
class HybridModel {
 public:
  explicit HybridModel(ModelSpec spec);
  virtual ~HybridModel() = default;

  const ModelSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  int num_states() const { return static_cast<int>(spec_.states.size()); }
  int num_parameters() const { return static_cast<int>(spec_.parameters.size()); }
  int num_surfaces() const { return static_cast<int>(spec_.surfaces.size()); }
  int num_walls() const { return static_cast<int>(spec_.walls.size()); }

  // Parameters and choices. Setters validate and throw InputError naming the input.
  const Vector& parameters() const { return parameters_; }
  // Changes whenever a parameter or choice is set: lets evaluators cache parameter-only values.
  std::uint64_t parameter_version() const { return parameter_version_; }
  double parameter(std::string_view name) const;
  void SetParameter(std::string_view name, double value);
  const std::vector<int>& choices() const { return choices_; }
  std::string choice(std::string_view name) const;
  void SetChoice(std::string_view name, std::string_view value);
  // `name=value` text as given on a command line: a choice value or a number.
  void SetFromText(std::string_view name, std::string_view value);

  // The model's default initial state (a model may compute it from the parameters).
  virtual Vector InitialState() const;
  // Discrete state for a point x: sides from the signs of g (g = 0 counts as +1), no sliding.
  DiscreteState DiscreteAt(const Vector& x) const;

  // --- numeric interface (x, f of length n; matrices column-major, n x n or n x m) ---
  virtual void FreeField(const DiscreteState& d, const double* x, double* f) const = 0;
  virtual void FreeJacobian(const DiscreteState& d, const double* x, double* dfdx) const = 0;
  // Per column, the rows where FreeJacobian can write anything but 0 (in every discrete state);
  // every other entry it sets to exactly 0. Null if the model does not know (then any may be
  // nonzero).
  virtual const std::vector<std::vector<int>>* FreeJacobianStructure() const { return nullptr; }
  virtual void FreeParameterJacobian(const DiscreteState& d, const double* x, double* dfdp) const = 0;
  virtual double Surface(int k, const DiscreteState& d, const double* x) const = 0;
  // Every surface's g into g (length num_surfaces()), each as Surface gives it: what a step's
  // root check needs, in one pass for models that share work between their surfaces.
  virtual void Surfaces(const DiscreteState& d, const double* x, double* g) const;
  // Some entries of the free field, values[i] = f[rows[i]], each as FreeField gives it: a
  // wall's push reads one joint's rows of a network's field.
  virtual void FreeFieldRows(const DiscreteState& d, const double* x, const std::vector<int>& rows,
                             double* values) const;
  virtual void SurfaceGradient(int k, const DiscreteState& d, const double* x, double* grad) const = 0;
  virtual double Wall(int j, const DiscreteState& d, const double* x) const = 0;
  virtual void WallGradient(int j, const DiscreteState& d, const double* x, double* grad) const = 0;
  // Derivatives of g_k and c_j with respect to the parameters (length m): how a parameter moves
  // a switching surface or a wall, which static parameter sensitivities need.
  virtual void SurfaceParameterGradient(int k, const DiscreteState& d, const double* x,
                                        double* grad) const = 0;
  virtual void WallParameterGradient(int j, const DiscreteState& d, const double* x,
                                     double* grad) const = 0;
  // The reset map of guard k (a kReset surface), x+ = R_k(x-), and its exact derivatives with
  // respect to the state (n x n) and the parameters (n x m). Models without guards need not
  // implement them (the defaults throw std::logic_error).
  virtual void Reset(int k, const DiscreteState& d, const double* x, double* x_after) const;
  virtual void ResetJacobian(int k, const DiscreteState& d, const double* x, double* dRdx) const;
  virtual void ResetParameterJacobian(int k, const DiscreteState& d, const double* x,
                                      double* dRdp) const;
  virtual std::unique_ptr<HybridModel> Clone() const = 0;

  // A network's composite model shows its instances and coupling terms (model/network.h);
  // other models have none.
  virtual const NetworkView* network() const { return nullptr; }

 private:
  ModelSpec spec_;
  Vector parameters_;
  std::vector<int> choices_;
  std::uint64_t parameter_version_ = 1;
};

}  // namespace nsprc
