// A user-defined non-smooth oscillator, built against an installed nsprc: a damped linear
// oscillator driven by a relay that switches with the sign of the velocity,
//
//   x' = y
//   y' = -omega^2 (x - b s) - 2 zeta omega y,    s = sign(y),
//
// so the field jumps by 2 omega^2 b across the switching surface y = 0. In y > 0 the state
// spirals around (b, 0), in y < 0 around (-b, 0); each half turn takes pi / omega_d with
// omega_d = omega sqrt(1 - zeta^2) and shrinks the distance to the centre by
// r = exp(-pi zeta / sqrt(1 - zeta^2)). With the symmetry (x, y) -> (-x, -y), the turning point
// x = -A on y = 0 maps to x = b (1 + r) + r A, a contraction whose fixed point
// A = b (1 + r) / (1 - r) is the limit cycle:
//
//   period T = 2 pi / omega_d,   nontrivial Floquet multiplier r^2 (< 1: stable).
//
// Since every half turn takes pi / omega_d whatever its amplitude, the isochrons are the rays from
// the current centre, and the iPRC is known too: z . (x - s b, y) = 0 and z . F = 1.
//
// The program finds the cycle, checks it against these closed forms, computes the iPRC by the
// adjoint method (with the saltation matrix at both relay switches), prints the diagnostics and
// writes iprc.csv. Exit code 0 on success, 1 on any failure or failed check.
//
// Usage: relay_oscillator [OUTPUT_DIR]   (default: the current directory)

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "nsprc/model/autodiff_model.h"
#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/prc/adjoint_iprc.h"

namespace {

enum State { kX, kY };
enum Parameter { kZeta, kOmega, kB };
enum Surface { kVelocitySign, kPhaseSection };

struct RelayEquations {
  static nsprc::ModelSpec Spec() {
    using nsprc::ParameterDomain;
    using nsprc::SurfaceKind;
    nsprc::ModelSpec s;
    s.name = "relay-oscillator";
    s.title = "Damped linear oscillator with relay feedback on the sign of the velocity";
    s.time_unit = "1";
    s.states = {{"x", "1", "position"}, {"y", "1", "velocity"}};
    s.parameters = {
        {"zeta", 0.2, "1", "damping ratio (0 < zeta < 1)", ParameterDomain::kPositive},
        {"omega", 1.0, "1", "natural angular frequency", ParameterDomain::kPositive},
        {"b", 1.0, "1", "relay amplitude, as a shift of the rest position",
         ParameterDomain::kPositive}};
    s.surfaces = {{"y = 0", SurfaceKind::kJump, "the relay switches with the sign of the velocity"},
                  {"x = 0", SurfaceKind::kMarker, "phase reference"}};
    s.phase_reference = {kPhaseSection, +1};  // phase zero: x crosses 0 upward (y > 0)
    s.initial_state = {0.0, 1.0};
    s.default_t_end = 60.0;
    return s;
  }

  template <class T>
  void Field(const nsprc::DiscreteState& d, const T* x, const T* p, T* dxdt) const {
    const double relay = d.Above(kVelocitySign) ? 1.0 : -1.0;
    dxdt[kX] = x[kY];
    dxdt[kY] =
        -p[kOmega] * p[kOmega] * (x[kX] - relay * p[kB]) - 2.0 * p[kZeta] * p[kOmega] * x[kY];
  }
  template <class T>
  T Surface(int k, const nsprc::DiscreteState&, const T* x, const T*) const {
    return k == kVelocitySign ? x[kY] : x[kX];
  }
  template <class T>
  T Wall(int, const nsprc::DiscreteState&, const T*, const T*) const {
    return T(1.0);  // no hard walls
  }
};

// Checks `error <= tolerance`, printing the comparison either way.
bool Check(const char* what, double error, double tolerance) {
  const bool ok = std::isfinite(error) && error <= tolerance;
  std::printf("  check %-40s %.3e (<= %.0e) %s\n", what, error, tolerance, ok ? "ok" : "FAILED");
  return ok;
}

int Run(const std::filesystem::path& out_dir) {
  nsprc::AutoDiffModel<RelayEquations> model;
  const double zeta = model.parameter("zeta");
  const double omega = model.parameter("omega");
  const double b = model.parameter("b");

  const nsprc::LimitCycle cycle = nsprc::FindLimitCycle(model, model.InitialState());
  std::printf("%s: cycle %s%s%s\n", model.name().c_str(), nsprc::ToString(cycle.status),
              cycle.message.empty() ? "" : ": ", cycle.message.c_str());
  if (!cycle.ok()) return 1;
  std::printf("  period %.12f (%d transient periods, %d Newton iterations)\n", cycle.period,
              cycle.transient_periods, cycle.newton_iterations);
  std::printf("  phase zero at x0 = (%.12f, %.12f)\n", cycle.x0[kX], cycle.x0[kY]);
  for (const auto& mu : cycle.multipliers) {
    std::printf("  Floquet multiplier %.12f %+.3ei  |mu| = %.12f\n", mu.real(), mu.imag(),
                std::abs(mu));
  }
  std::printf("  trivial multiplier error %.3e, closure residual %.3e\n",
              cycle.trivial_multiplier_error, cycle.closure_residual);

  const nsprc::Iprc iprc = nsprc::ComputeIprc(model, cycle);
  if (!iprc.ok()) return 1;
  std::printf("  iPRC: %zu samples, z0 = (%.12f, %.12f)\n", iprc.samples.size(), iprc.z0[kX],
              iprc.z0[kY]);
  std::printf("  max |z.F - 1| %.3e, periodicity error %.3e\n", iprc.max_normalization_error,
              iprc.periodicity_error);

  // The closed forms of the header comment.
  const double root = std::sqrt(1.0 - zeta * zeta);
  const double period = 2.0 * std::numbers::pi / (omega * root);
  const double r = std::exp(-std::numbers::pi * zeta / root);
  const double amplitude = b * (1.0 + r) / (1.0 - r);
  std::complex<double> nontrivial = 1.0;  // the multiplier farthest from the trivial one
  for (const auto& mu : cycle.multipliers) {
    if (std::abs(mu - cycle.trivial_multiplier) > std::abs(nontrivial - cycle.trivial_multiplier)) {
      nontrivial = mu;
    }
  }
  double amplitude_error = 0.0;  // at every relay switch |x| = A
  int switches = 0;
  for (const auto& event : cycle.trajectory.events) {
    if (event.kind != nsprc::EventKind::kCrossing || event.index != kVelocitySign) continue;
    amplitude_error =
        std::max(amplitude_error, std::abs(std::abs(event.x[kX]) - amplitude) / amplitude);
    ++switches;
  }
  // The isochrons are the rays from the current centre (s b, 0), s = sign(y): each half turn takes
  // pi / omega_d whatever its amplitude, so a perturbation along x - (s b, 0) shifts no switching
  // time. Hence z . (x - s b, y) = 0 all along the cycle, which with z . F = 1 fixes z.
  const nsprc::Trajectory& orbit = cycle.trajectory;
  if (orbit.dense.empty()) {
    std::fprintf(stderr, "error: the cycle has no dense output\n");
    return 1;
  }
  std::vector<nsprc::Vector> states;  // the cycle's state at each iPRC sample
  double isochron_error = 0.0;
  for (const auto& sample : iprc.samples) {
    nsprc::Vector x(2);
    if (sample.event >= 0) {
      x = orbit.events[sample.event].x;
    } else {
      orbit.dense.Evaluate(sample.t, x.data());
    }
    nsprc::Vector radial = x;
    radial[kX] -= (x[kY] >= 0.0 ? 1.0 : -1.0) * b;
    isochron_error = std::max(
        isochron_error, std::abs(sample.z.dot(radial)) / (sample.z.norm() * radial.norm()));
    states.push_back(x);
  }
  std::printf("  closed form: period %.12f, multiplier %.12f, turning points |x| = %.12f\n", period,
              r * r, amplitude);

  bool ok = true;
  // The cycle is integrated at rtol = atol = 1e-10; 1e-7 leaves room for event location and the
  // accumulation over one period.
  ok &= Check("period vs 2 pi / omega_d (relative)", std::abs(cycle.period - period) / period,
              1e-7);
  ok &= Check("turning points vs A (relative)", amplitude_error, 1e-7);
  // The monodromy comes from a variational integration at the same accuracy.
  ok &= Check("multiplier vs r^2", std::abs(nontrivial - r * r), 1e-6);
  ok &= Check("relay switches per period, minus 2", std::abs(switches - 2), 0.5);
  // |cos| of the angle between z and the isochron, zero to the integration accuracy.
  ok &= Check("iPRC normal to the isochrons", isochron_error, 1e-6);
  // z.F = 1 holds exactly along the adjoint flow and is preserved by the jumps; a violation above
  // 1e-6 means a wrong saltation or a poorly resolved backward sweep.
  ok &= Check("max |z.F - 1|", iprc.max_normalization_error, 1e-6);
  ok &= Check("periodicity error", iprc.periodicity_error, 1e-6);

  std::filesystem::create_directories(out_dir);
  const std::filesystem::path file = out_dir / "iprc.csv";
  std::ofstream csv(file);
  csv << "t,phase,x,y,z_x,z_y,event\n";
  csv.precision(17);
  for (size_t i = 0; i < iprc.samples.size(); ++i) {
    const nsprc::IprcSample& s = iprc.samples[i];
    csv << s.t << ',' << s.t / cycle.period << ',' << states[i][kX] << ',' << states[i][kY] << ','
        << s.z[kX] << ',' << s.z[kY] << ',' << s.event << '\n';
  }
  csv.close();
  if (!csv) {
    std::fprintf(stderr, "error: could not write %s\n", file.string().c_str());
    return 1;
  }
  std::printf("  wrote %s\n", file.string().c_str());
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // line by line, so a crash still shows the progress
  try {
    return Run(argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::current_path());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
