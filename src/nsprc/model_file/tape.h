#pragma once

// A flat program over registers that evaluates some outputs of a Graph, templated on the scalar
// so that the same program gives values (double) and exact derivatives (AutoDiff). Every node the
// outputs need is evaluated once, in id order (arguments before their users).
//
// Run executes a compact form of the same program: the loads of states, parameters and constants
// first, then the operations, each 24 bytes, ordered by their depth in the graph and grouped by
// kind within a depth. A group runs as one loop: an interpreter's cost is mostly its dispatch, and
// a network's joints repeat the same operations at the same depths (the 10-joint chain's field:
// 983 operations in 33 groups). Every register gets the value it gets in `code` order.
//
// With derivative vectors of a fixed size (a state Jacobian's directions, as AutoDiffModel seeds
// them: the parameters carry none) Run splits the program: the operations on no state (a
// parameter's function, an eighth of sns-chain's field) run on values alone, and an addition,
// subtraction, product or quotient with one such operand (half of them) scales or shifts the
// other's derivatives only. The numbers are those of the whole program, but the sign of a zero
// derivative and a NaN from a zero derivative times an infinite value.

#include <cmath>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "nsprc/model/discrete_state.h"
#include "nsprc/model_file/expression_graph.h"

namespace nsprc::model_file {

struct Instruction {
  Op op;
  int a = -1, b = -1, c = -1;  // registers
  int index = -1;
  double value = 0.0;
  int first_choice = 0;  // kChoice: registers in Tape::choice_registers
  int choice_count = 0;  // kChoice: how many
};

// One operation of Tape::Run's form: register dst = op(a, b, c). kPowConst's exponent is
// Tape::exponents[aux]; kSide reads side aux with sign c, kChoice choice aux from registers c on.
struct Operation {
  Op op;
  int dst, a, b, c, aux;
};

// Which operand of an arithmetic operation on a state depends on no state (see Tape); a sum's or
// product's is always the second.
enum class Passive : uint8_t { kNone, kA, kB };

struct Load {
  int dst, index;  // register dst = x[index] or p[index]
};

// Operations [begin, end) of Tape::operations, all `op`; in Tape::active_operations also all
// with the same operand on no state (`passive`).
struct OperationGroup {
  Op op;
  int begin, end;
  Passive passive = Passive::kNone;
};

struct Tape {
  std::vector<Instruction> code;  // register i is code[i]'s result
  std::vector<int> choice_registers;
  std::vector<int> outputs;  // registers

  // What Run executes (from `code`, by Of).
  std::vector<Load> state_loads, parameter_loads;
  std::vector<std::pair<int, double>> constants;  // register, value
  std::vector<Operation> operations;  // by depth, then by op: none reads a later one's register
  std::vector<OperationGroup> groups;
  std::vector<double> exponents;
  // The split form for state directions: the operations on no state, on values; those on a
  // state, grouped also by their passive operand; the registers on no state those read whole (a
  // select's branch, a power's exponent), lifted to T; and which registers are on no state (an
  // output among them is read from the values).
  std::vector<Operation> passive_operations, active_operations;
  std::vector<OperationGroup> passive_groups, active_groups;
  std::vector<int> lifted;
  std::vector<char> passive;  // per register

  // The program for `outputs` (node ids of `graph`).
  static Tape Of(const Graph& graph, const std::vector<int>& outputs);

  template <class T>
  void Run(const DiscreteState& d, const T* x, const T* p, T* out) const;
  // Fills Run's form from `code` afresh (Of calls it; again after editing `code`).
  void Compact();

  // For each output, the states it can depend on, over every side, choice and branch (sorted).
  std::vector<std::vector<int>> OutputStates(int num_states) const;

 private:
  // Fills the split form from the compact one (Compact calls it).
  void SplitForStateDirections(const std::vector<int>& depth);
  // The groups' operations on registers r; `values`: those of the registers on no state, read by
  // the groups of one passive operand (with T a derivative type).
  template <class T>
  void RunGroups(const std::vector<OperationGroup>& run_groups,
                 const std::vector<Operation>& run_operations, const DiscreteState& d, T* r,
                 const double* values) const;
};

// f(x) with derivative f'(x) = slope, for the functions the AutoDiff scalar lacks.
template <class T>
T Chain(const T& x, double value, double slope) {
  if constexpr (std::is_same_v<T, double>) {
    return value;
  } else {
    return T(value, x.derivatives() * slope);
  }
}
template <class T>
double ValueOf(const T& x) {
  if constexpr (std::is_same_v<T, double>) {
    return x;
  } else {
    return x.value();
  }
}

// Whether T carries a fixed number of derivative directions (AutoDiffModel's state Jacobians).
template <class T>
constexpr bool kStateDirections = [] {
  if constexpr (std::is_same_v<T, double>) {
    return false;
  } else {
    return T::DerType::SizeAtCompileTime != Eigen::Dynamic;
  }
}();

template <class T>
void Tape::Run(const DiscreteState& d, const T* x, const T* p, T* out) const {
  thread_local std::vector<T> registers;
  // Never shrunk: a thread alternates between the field's tape and the smaller ones of the
  // surfaces, and growing again would clear the difference at every run.
  if (registers.size() < code.size()) registers.resize(code.size());
  T* r = registers.data();
  if constexpr (kStateDirections<T>) {
    thread_local std::vector<double> values;
    if (values.size() < code.size()) values.resize(code.size());
    double* v = values.data();
    for (const auto& [dst, value] : constants) v[dst] = value;
    for (const Load& load : parameter_loads) v[load.dst] = p[load.index].value();
    for (const Load& load : state_loads) r[load.dst] = x[load.index];
    RunGroups(passive_groups, passive_operations, d, v, nullptr);
    for (int k : lifted) r[k] = T(v[k]);
    RunGroups(active_groups, active_operations, d, r, v);
    for (size_t k = 0; k < outputs.size(); ++k) {
      out[k] = passive[outputs[k]] ? T(v[outputs[k]]) : r[outputs[k]];
    }
  } else {
    for (const auto& [dst, value] : constants) r[dst] = T(value);
    for (const Load& load : state_loads) r[load.dst] = x[load.index];
    for (const Load& load : parameter_loads) r[load.dst] = p[load.index];
    RunGroups(groups, operations, d, r, nullptr);
    for (size_t k = 0; k < outputs.size(); ++k) out[k] = r[outputs[k]];
  }
}

template <class T>
void Tape::RunGroups(const std::vector<OperationGroup>& run_groups,
                     const std::vector<Operation>& run_operations, const DiscreteState& d, T* r,
                     const double* values) const {
  using std::cos, std::exp, std::log, std::pow, std::sin, std::sqrt, std::tan;
  for (const OperationGroup& group : run_groups) {
    const Operation* const begin = run_operations.data() + group.begin;
    const Operation* const end = run_operations.data() + group.end;
    auto each = [&](auto&& operation) {
      for (const Operation* in = begin; in != end; ++in) operation(*in);
    };
    if constexpr (!std::is_same_v<T, double>) {
      // One operand on no state, read from the values: as the whole program's T, without the
      // terms of its zero derivatives (Eigen's quotient of two is (a' b - b' a) / b^2).
      if (group.passive == Passive::kB) {
        switch (group.op) {
          case Op::kAdd: each([&](const Operation& in) { r[in.dst] = r[in.a] + values[in.b]; }); break;
          case Op::kSub: each([&](const Operation& in) { r[in.dst] = r[in.a] - values[in.b]; }); break;
          case Op::kMul: each([&](const Operation& in) { r[in.dst] = r[in.a] * values[in.b]; }); break;
          case Op::kDiv:
            each([&](const Operation& in) {
              const double b = values[in.b];
              r[in.dst] = T(r[in.a].value() / b, (r[in.a].derivatives() * b) * (1.0 / (b * b)));
            });
            break;
          default: break;
        }
        continue;
      }
      if (group.passive == Passive::kA) {  // a difference or quotient (sums, products: kB)
        switch (group.op) {
          case Op::kSub: each([&](const Operation& in) { r[in.dst] = values[in.a] - r[in.b]; }); break;
          case Op::kDiv:
            each([&](const Operation& in) {
              const double a = values[in.a], b = r[in.b].value();
              r[in.dst] = T(a / b, (-(r[in.b].derivatives() * a)) * (1.0 / (b * b)));
            });
            break;
          default: break;
        }
        continue;
      }
    }
    switch (group.op) {
      case Op::kConst:
      case Op::kState:
      case Op::kParam: break;  // loaded by Run
      case Op::kAdd: each([&](const Operation& in) { r[in.dst] = r[in.a] + r[in.b]; }); break;
      case Op::kSub: each([&](const Operation& in) { r[in.dst] = r[in.a] - r[in.b]; }); break;
      case Op::kMul: each([&](const Operation& in) { r[in.dst] = r[in.a] * r[in.b]; }); break;
      case Op::kDiv: each([&](const Operation& in) { r[in.dst] = r[in.a] / r[in.b]; }); break;
      case Op::kNeg: each([&](const Operation& in) { r[in.dst] = -r[in.a]; }); break;
      case Op::kPowConst:
        each([&](const Operation& in) {
          const double exponent = exponents[in.aux];
          r[in.dst] = exponent == 2.0 ? T(r[in.a] * r[in.a]) : T(pow(r[in.a], exponent));
        });
        break;
      case Op::kPow:
        each([&](const Operation& in) {
          // log a held in a T: Eigen's AutoDiff sizes a constant's empty derivatives to the
          // other operand's only when both are plain vectors, not unevaluated expressions (2^x).
          const T log_a = log(r[in.a]);
          r[in.dst] = exp(r[in.b] * log_a);
        });
        break;
      case Op::kExp: each([&](const Operation& in) { r[in.dst] = exp(r[in.a]); }); break;
      case Op::kLog: each([&](const Operation& in) { r[in.dst] = log(r[in.a]); }); break;
      case Op::kLog10:
        each([&](const Operation& in) { r[in.dst] = log(r[in.a]) / std::log(10.0); });
        break;
      case Op::kSqrt: each([&](const Operation& in) { r[in.dst] = sqrt(r[in.a]); }); break;
      case Op::kSin: each([&](const Operation& in) { r[in.dst] = sin(r[in.a]); }); break;
      case Op::kCos: each([&](const Operation& in) { r[in.dst] = cos(r[in.a]); }); break;
      case Op::kTan: each([&](const Operation& in) { r[in.dst] = tan(r[in.a]); }); break;
      case Op::kAsin:
        each([&](const Operation& in) {
          const double v = ValueOf(r[in.a]);
          r[in.dst] = Chain(r[in.a], std::asin(v), 1.0 / std::sqrt(1.0 - v * v));
        });
        break;
      case Op::kAcos:
        each([&](const Operation& in) {
          const double v = ValueOf(r[in.a]);
          r[in.dst] = Chain(r[in.a], std::acos(v), -1.0 / std::sqrt(1.0 - v * v));
        });
        break;
      case Op::kAtan:
        each([&](const Operation& in) {
          const double v = ValueOf(r[in.a]);
          r[in.dst] = Chain(r[in.a], std::atan(v), 1.0 / (1.0 + v * v));
        });
        break;
      case Op::kAtan2:
        each([&](const Operation& in) {
          // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
          const double y = ValueOf(r[in.a]), x = ValueOf(r[in.b]), r2 = x * x + y * y;
          r[in.dst] = Chain(r[in.a], std::atan2(y, x), x / r2) + Chain(r[in.b], 0.0, -y / r2);
        });
        break;
      case Op::kSinh:
        each([&](const Operation& in) {
          const double v = ValueOf(r[in.a]);
          r[in.dst] = Chain(r[in.a], std::sinh(v), std::cosh(v));
        });
        break;
      case Op::kCosh:
        each([&](const Operation& in) {
          const double v = ValueOf(r[in.a]);
          r[in.dst] = Chain(r[in.a], std::cosh(v), std::sinh(v));
        });
        break;
      case Op::kTanh:
        each([&](const Operation& in) {
          const double th = std::tanh(ValueOf(r[in.a]));
          r[in.dst] = Chain(r[in.a], th, 1.0 - th * th);
        });
        break;
      case Op::kSide:
        each([&](const Operation& in) { r[in.dst] = d.side[in.aux] * in.c > 0 ? r[in.a] : r[in.b]; });
        break;
      case Op::kIfValue:
        each([&](const Operation& in) { r[in.dst] = r[in.a] >= 0.0 ? r[in.b] : r[in.c]; });
        break;
      case Op::kAbsValue:
        each([&](const Operation& in) { r[in.dst] = r[in.a] >= 0.0 ? r[in.a] : T(-r[in.a]); });
        break;
      case Op::kChoice:
        each([&](const Operation& in) { r[in.dst] = r[choice_registers[in.c + d.choice[in.aux]]]; });
        break;
    }
  }
}

}  // namespace nsprc::model_file
