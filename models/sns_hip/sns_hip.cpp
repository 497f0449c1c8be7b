#include "models/sns_hip/sns_hip.h"

#include <cmath>
#include <numbers>

#include "nsprc/model/autodiff_model.h"

namespace nsprc {
namespace sns_hip {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kPhaseAngle = 10.0 * kDegree;

struct Equations {
  // Checked against Spec() when the model is built.
  static constexpr int kNumStates = sns_hip::kNumStates;
  static constexpr int kNumParameters = sns_hip::kNumParameters;
  static constexpr int kNumSurfaces = sns_hip::kNumSurfaces;
  static constexpr int kNumWalls = sns_hip::kNumWalls;
  static constexpr int kNumChoices = sns_hip::kNumChoices;

  static ModelSpec Spec();

  template <class T>
  void Field(const DiscreteState& d, const T* x, const T* p, T* dxdt) const {
    using std::exp;
    using std::sqrt;
    const T& range = p[kR];
    const T& slope = p[kS];
    // Piecewise-linear synapse and clip, each region chosen by the frozen discrete state.
    auto clip = [&](const T& u, int zero, int top) -> T {
      if (!d.Above(zero)) return T(0.0);
      return d.Above(top) ? range : u;
    };
    auto g_syn = [&](const T& u, int zero, int top) -> T {
      if (!d.Above(zero)) return T(0.0);
      return d.Above(top) ? p[kGsyn] : T(p[kGsyn] * u / range);
    };
    auto m_inf = [&](const T& v) -> T { return 1.0 / (1.0 + exp(slope * (range - v))); };
    auto h_inf = [&](const T& v) -> T { return 1.0 / (1.0 + 0.5 * exp(slope * v)); };
    auto tau_h = [&](const T& v) -> T {
      return p[kTauhMax] * h_inf(v) * sqrt(0.5 * exp(slope * v));
    };

    const T& current = x[kI];
    const T& omega = x[kOmega];
    const T& u1 = x[kU1];
    const T& u2 = x[kU2];
    const T gain = 4.0 * p[kKv] / range;  // V per mV: caps the commanded speed at 4 rad/s
    const T v_in = gain * (clip(u1, kU1Zero, kU1Range) - clip(u2, kU2Zero, kU2Range));
    const double friction_sign = d.Above(kFrictionSign) ? 1.0 : -1.0;

    // Motor, SI units, derivatives per ms.
    dxdt[kI] = (v_in - p[kKv] * omega - p[kRm] * current) / p[kL] / 1000.0;
    dxdt[kTheta] = omega / 1000.0;
    dxdt[kOmega] = (p[kKt] * current - p[kB] * omega - friction_sign * p[kTauExt]) / p[kJ] / 1000.0;

    // Neurons: mV, nA, uS, nF, ms.
    const T g_fb1 = d.Above(kFlexion) ? p[kGfb] : T(0.0);
    const T g_fb2 = d.Above(kExtension) ? p[kGfb] : T(0.0);
    dxdt[kU1] = (-p[kGm] * u1 + g_syn(u2, kU2Zero, kU2Range) * (p[kDEsyn] - u1) +
                 p[kGNa] * m_inf(u1) * x[kH1] * (p[kDENa] - u1) + p[kIapp] +
                 g_fb1 * (p[kDEfb] - u1)) / p[kCm];
    dxdt[kU2] = (-p[kGm] * u2 + g_syn(u1, kU1Zero, kU1Range) * (p[kDEsyn] - u2) +
                 p[kGNa] * m_inf(u2) * x[kH2] * (p[kDENa] - u2) + p[kIapp] +
                 g_fb2 * (p[kDEfb] - u2)) / p[kCm];
    dxdt[kH1] = (h_inf(u1) - x[kH1]) / tau_h(u1);
    dxdt[kH2] = (h_inf(u2) - x[kH2]) / tau_h(u2);
  }

  template <class T>
  T Surface(int k, const DiscreteState& d, const T* x, const T* p) const {
    switch (k) {
      case kFlexion: return x[kTheta] - p[kThetaFlx] * kDegree;    // >= 0: Gfb1 on
      case kExtension: return p[kThetaExt] * kDegree - x[kTheta];  // >= 0: Gfb2 on
      case kFrictionSign:
        return d.Choice(kFriction) == kFrictionOmega ? x[kOmega] : x[kTheta];
      case kU1Zero: return x[kU1];
      case kU1Range: return x[kU1] - p[kR];
      case kU2Zero: return x[kU2];
      case kU2Range: return x[kU2] - p[kR];
      default: return x[kTheta] - kPhaseAngle;
    }
  }

  template <class T>
  T Wall(int j, const DiscreteState&, const T* x, const T* p) const {
    return j == kCurrentMax ? T(p[kImax] - x[kI]) : T(x[kI] + p[kImax]);
  }
};

ModelSpec Equations::Spec() {
  ModelSpec s;
  s.name = "sns-hip";
  s.title = "SNS hip joint: half-center CPG driving a current-limited DC motor";
  s.time_unit = "ms";
  s.states = {
      {"I", "A", "motor current"},
      {"theta", "rad", "hip angle", 180.0 / std::numbers::pi, "deg"},
      {"omega", "rad/s", "hip angular velocity"},
      {"U1", "mV", "activation of neuron 1 (flexor)"},
      {"U2", "mV", "activation of neuron 2 (extensor)"},
      {"h1", "1", "sodium inactivation of neuron 1"},
      {"h2", "1", "sodium inactivation of neuron 2"},
  };
  using D = ParameterDomain;
  s.parameters = {
      {"Kv", 5.7886, "V/(rad/s)", "motor speed constant", D::kPositive},
      {"Rm", 0.608, "Ohm", "armature resistance", D::kPositive},
      {"L", 0.000463, "H", "armature inductance", D::kPositive},
      {"Kt", 4.11, "Nm/A", "torque constant", D::kPositive},
      {"B", 0.859, "Nm/(rad/s)", "viscous friction", D::kNonNegative},
      {"tau_ext", 2.38, "Nm", "external (static friction) torque", D::kNonNegative},
      {"J", 0.444, "kg m^2", "moment of inertia", D::kPositive},
      {"I_max", 8.76, "A", "hard current limit |I| <= I_max", D::kPositive},
      {"Gm", 1.0, "uS", "membrane conductance", D::kPositive},
      {"gsyn", 0.2819, "uS", "maximum synaptic conductance", D::kNonNegative},
      {"dEsyn", -100.0, "mV", "synaptic reversal potential"},
      {"GNa", 3.1455, "uS", "persistent sodium conductance", D::kNonNegative},
      {"dENa", 50.0, "mV", "sodium reversal potential"},
      {"I_app", 0.0, "nA", "applied current"},
      {"Cm", 5.0, "nF", "membrane capacitance", D::kPositive},
      {"tauh_max", 300.0, "ms", "maximum sodium inactivation time constant", D::kPositive},
      {"R", 20.0, "mV", "voltage range of the neurons", D::kPositive},
      {"S", 0.05, "1/mV", "slope of the sigmoids"},
      {"theta_flx", 30.0, "deg", "flexion trigger: feedback onto neuron 1 for theta >= theta_flx"},
      {"theta_ext", -10.0, "deg",
       "extension trigger: feedback onto neuron 2 for theta <= theta_ext"},
      {"gfb", 0.1, "uS", "feedback synapse conductance", D::kNonNegative},
      {"dEfb", -100.0, "mV", "feedback reversal potential"},
  };
  s.choices = {{"friction", {"theta", "omega"}, kFrictionTheta,
                "sign of the friction torque: sign(theta) (as printed in Fitzpatrick et al.) or "
                "sign(omega) (Coulomb friction)"}};
  s.surfaces = {
      {"theta = theta_flx", SurfaceKind::kJump, "feedback onto neuron 1 on/off"},
      {"theta = theta_ext", SurfaceKind::kJump, "feedback onto neuron 2 on/off"},
      {"friction sign", SurfaceKind::kJump, "theta = 0 (friction=theta) or omega = 0"},
      {"U1 = 0", SurfaceKind::kKink, "synapse from neuron 1 and motor drive start"},
      {"U1 = R", SurfaceKind::kKink, "synapse from neuron 1 and motor drive saturate"},
      {"U2 = 0", SurfaceKind::kKink, "synapse from neuron 2 and motor drive start"},
      {"U2 = R", SurfaceKind::kKink, "synapse from neuron 2 and motor drive saturate"},
      {"theta = 10 deg", SurfaceKind::kMarker, "phase reference"},
  };
  // With Coulomb friction the hip sticks where the motor torque at a turnaround is below tau_ext:
  // it slides along omega = 0 (Filippov).
  s.surfaces[kFrictionSign].filippov = true;
  s.walls = {{"I <= I_max", "current limit of the motor controller"},
             {"I >= -I_max", "current limit of the motor controller"}};
  s.phase_reference = {kPhaseSection, +1};
  const double h0 = 1.0 / 1.5;  // h_inf(0)
  // At rest with the current above the breakaway value tau_ext/Kt = 0.58 A: from I = 0 the hip
  // would first stick at theta = 0 (sliding on the friction surface). See README.md.
  s.initial_state = {1.0, 0.0, 0.0, 5.0, 0.0, h0, h0};
  s.default_t_end = 5000.0;
  s.plot_panels = {{"U1", "U2"}, {"h1", "h2"}, {"I"}, {"theta"}, {"omega"}};
  return s;
}

}  // namespace
}  // namespace sns_hip

std::unique_ptr<HybridModel> MakeSnsHip() {
  return std::make_unique<AutoDiffModel<sns_hip::Equations>>();
}

}  // namespace nsprc
