#pragma once

// A flat program over registers that evaluates some outputs of a Graph, templated on the scalar
// so that the same program gives values (double) and exact derivatives (AutoDiff). Every node the
// outputs need is evaluated once, in id order (arguments before their users).

#include <cmath>
#include <type_traits>
#include <vector>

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

struct Tape {
  std::vector<Instruction> code;  // register i is code[i]'s result
  std::vector<int> choice_registers;
  std::vector<int> outputs;  // registers

  // The program for `outputs` (node ids of `graph`).
  static Tape Of(const Graph& graph, const std::vector<int>& outputs);

  template <class T>
  void Run(const DiscreteState& d, const T* x, const T* p, T* out) const;

  // For each output, the states it can depend on, over every side, choice and branch (sorted).
  std::vector<std::vector<int>> OutputStates(int num_states) const;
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

template <class T>
void Tape::Run(const DiscreteState& d, const T* x, const T* p, T* out) const {
  using std::cos, std::exp, std::log, std::pow, std::sin, std::sqrt, std::tan;
  thread_local std::vector<T> r;
  // Never shrunk: a thread alternates between the field's tape and the smaller ones of the
  // surfaces, and growing again would clear the difference at every run.
  if (r.size() < code.size()) r.resize(code.size());
  for (size_t i = 0; i < code.size(); ++i) {
    const Instruction& in = code[i];
    switch (in.op) {
      case Op::kConst: r[i] = T(in.value); break;
      case Op::kState: r[i] = x[in.index]; break;
      case Op::kParam: r[i] = p[in.index]; break;
      case Op::kAdd: r[i] = r[in.a] + r[in.b]; break;
      case Op::kSub: r[i] = r[in.a] - r[in.b]; break;
      case Op::kMul: r[i] = r[in.a] * r[in.b]; break;
      case Op::kDiv: r[i] = r[in.a] / r[in.b]; break;
      case Op::kNeg: r[i] = -r[in.a]; break;
      case Op::kPowConst:
        r[i] = in.value == 2.0 ? T(r[in.a] * r[in.a]) : T(pow(r[in.a], in.value));
        break;
      case Op::kPow: {
        // log a held in a T: Eigen's AutoDiff sizes a constant's empty derivatives to the other
        // operand's only when both are plain vectors, not unevaluated expressions (2^x).
        const T log_a = log(r[in.a]);
        r[i] = exp(r[in.b] * log_a);
        break;
      }
      case Op::kExp: r[i] = exp(r[in.a]); break;
      case Op::kLog: r[i] = log(r[in.a]); break;
      case Op::kLog10: r[i] = log(r[in.a]) / std::log(10.0); break;
      case Op::kSqrt: r[i] = sqrt(r[in.a]); break;
      case Op::kSin: r[i] = sin(r[in.a]); break;
      case Op::kCos: r[i] = cos(r[in.a]); break;
      case Op::kTan: r[i] = tan(r[in.a]); break;
      case Op::kAsin: {
        const double v = ValueOf(r[in.a]);
        r[i] = Chain(r[in.a], std::asin(v), 1.0 / std::sqrt(1.0 - v * v));
        break;
      }
      case Op::kAcos: {
        const double v = ValueOf(r[in.a]);
        r[i] = Chain(r[in.a], std::acos(v), -1.0 / std::sqrt(1.0 - v * v));
        break;
      }
      case Op::kAtan: {
        const double v = ValueOf(r[in.a]);
        r[i] = Chain(r[in.a], std::atan(v), 1.0 / (1.0 + v * v));
        break;
      }
      case Op::kAtan2: {
        // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
        const double y = ValueOf(r[in.a]), x = ValueOf(r[in.b]), r2 = x * x + y * y;
        r[i] = Chain(r[in.a], std::atan2(y, x), x / r2) + Chain(r[in.b], 0.0, -y / r2);
        break;
      }
      case Op::kSinh: {
        const double v = ValueOf(r[in.a]);
        r[i] = Chain(r[in.a], std::sinh(v), std::cosh(v));
        break;
      }
      case Op::kCosh: {
        const double v = ValueOf(r[in.a]);
        r[i] = Chain(r[in.a], std::cosh(v), std::sinh(v));
        break;
      }
      case Op::kTanh: {
        const double th = std::tanh(ValueOf(r[in.a]));
        r[i] = Chain(r[in.a], th, 1.0 - th * th);
        break;
      }
      case Op::kSide: r[i] = d.side[in.index] * in.value > 0 ? r[in.a] : r[in.b]; break;
      case Op::kIfValue: r[i] = r[in.a] >= 0.0 ? r[in.b] : r[in.c]; break;
      case Op::kAbsValue: r[i] = r[in.a] >= 0.0 ? r[in.a] : T(-r[in.a]); break;
      case Op::kChoice: r[i] = r[choice_registers[in.first_choice + d.choice[in.index]]]; break;
    }
  }
  for (size_t k = 0; k < outputs.size(); ++k) out[k] = r[outputs[k]];
}

}  // namespace nsprc::model_file
