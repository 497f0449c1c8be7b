#include "nsprc/api/coupling_run.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "nsprc/api/cycle_run.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/api/report_text.h"
#include "nsprc/io/coupling_output.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model/network.h"
#include "nsprc/sim/accuracy.h"

namespace nsprc {
namespace {

// An interrupted run's status message: which stages were done and which not, so that what is
// missing is not read as a result (no locks, no checks).
std::string InterruptedStages(const CouplingRun& run) {
  const NetworkCoupling& c = run.coupling;
  const int instances = static_cast<int>(run.model->network()->instances().size());
  std::vector<std::string> done, missing;
  auto list = [](const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
    return out;
  };
  // The terms are named once every instance's cycle and iPRC are found.
  if (c.terms.empty()) {
    missing.push_back("the instances' own cycles and iPRCs (" +
                      std::to_string(c.instances.size()) + " of " + std::to_string(instances) +
                      " done)");
  } else {
    done.push_back("the instances' own cycles and iPRCs");
  }
  const int tabulated = static_cast<int>(std::count_if(c.terms.begin(), c.terms.end(), [&](const auto& t) {
    return c.Tabulated(t.h);
  }));
  const int terms = static_cast<int>(run.model->network()->couplings().size());
  if (tabulated == terms) {
    done.push_back("H of every coupling term");
  } else {
    missing.push_back("H of " + std::to_string(terms - tabulated) + " of " +
                      std::to_string(terms) + " coupling terms");
  }
  const bool pairs = !c.pairs.empty() && std::all_of(c.pairs.begin(), c.pairs.end(), [&](const auto& p) {
    return c.Tabulated(p.drift);
  });
  (pairs ? done : missing).push_back("the pairs' drifts and locked lags");
  if (!c.pairs_are_network) {
    (run.network_locks_done() ? done : missing).push_back("the whole network's phase model");
  }
  if (run.options.check) {
    if (c.checks.empty()) {
      missing.push_back("the check");
    } else {
      // A check run the interrupt stopped is not kept, and how many were due is not recorded.
      done.push_back(CountOf(static_cast<int>(c.checks.size()), "check run"));
      missing.push_back("any further check runs");
    }
  }
  if (!run.options.lag_params.empty()) missing.push_back("the lag sensitivities");
  if (missing.empty()) return "interrupted at its end: done: " + list(done);
  return "interrupted: " + (done.empty() ? "" : "done: " + list(done) + "; ") +
         "not done: " + list(missing);
}

// Weak coupling theory's error shrinks with the strength: in proportion for a lag it predicts
// to first order, faster where the first order vanishes. A configuration whose weakest check errs
// by more than sqrt(weakest / strongest strength) of its strongest (half, over the default
// factor of 4), and by a hundredth of a cycle, is beyond that range (a strength of 50 on
// Stuart-Landau distorts the cycles: its errors grew as the strength fell, 0.19 to 0.26 cycles).
// Smaller errors can grow too where a detuned lock nears the end of its range at the weaker
// strengths (a slope that vanishes there: 1e-4 to 4e-4 on a detuned ring), and say little.
std::string StrongCouplingWarning(const NetworkCoupling& c) {
  constexpr double kResolvedError = 1e-2;  // cycles
  std::map<int, std::pair<const LockCheck*, const LockCheck*>> ends;  // weakest, strongest
  for (const LockCheck& check : c.checks) {
    if (check.status != "ok" || !std::isfinite(check.error)) continue;
    auto& [weak, strong] = ends[check.configuration];
    if (weak == nullptr || check.coupling_scale < weak->coupling_scale) weak = &check;
    if (strong == nullptr || check.coupling_scale > strong->coupling_scale) strong = &check;
  }
  for (const auto& [configuration, pair] : ends) {
    const LockCheck& weak = *pair.first;
    const LockCheck& strong = *pair.second;
    if (!(weak.coupling_scale < strong.coupling_scale) || !(strong.error > kResolvedError) ||
        !(weak.error > std::sqrt(weak.coupling_scale / strong.coupling_scale) * strong.error)) {
      continue;
    }
    return "the check's lag errors do not shrink with the coupling strength (" +
           Significant(strong.error, 3) + " cycles at coupling_scale " +
           FormatNumber(strong.coupling_scale) + ", " + Significant(weak.error, 3) + " at " +
           FormatNumber(weak.coupling_scale) + ", configuration " +
           std::to_string(configuration + 1) +
           "): the predicted lags are off by more than weak coupling allows (a coupling too "
           "strong for it, or a lock near the end of its range), and the measured ones are the "
           "network's";
  }
  return "";
}

}  // namespace

CouplingRun RunCoupling(const HybridModel& model, const CouplingRunOptions& options,
                        const RunContext& context) {
  const Stopwatch clock;
  const NetworkView* view = model.network();
  if (view == nullptr) {
    throw InputError("coupling reads a network (a network file of instances and coupling terms, "
                     "docs/networks.md); " + QuoteInput(model.name()) + " is a single model");
  }
  if (view->couplings().empty()) {
    throw InputError("network " + QuoteInput(model.name()) + " has no coupling terms");
  }
  ValidateFields(options);
  // As every analysis of a single model: an atol for no state of it is refused, naming them.
  StateAbsoluteTolerances(model.spec(), options.accuracy);
  if (options.check && options.check_strengths.empty()) {
    throw InputError(OptionName("check") + " needs at least one " + OptionName("check_strengths"));
  }
  NetworkCouplingOptions analysis;
  analysis.cycle = CycleRunOptions{options.accuracy}.ToCycleOptions();
  analysis.cycle.simulation.stop_requested = context.interrupt_requested;
  analysis.iprc.accuracy = options.accuracy;
  analysis.lags = options.lags;
  analysis.check = options.check;
  analysis.check_strengths = options.check_strengths;
  analysis.threads = options.threads;
  for (const std::string& name : options.lag_params) {
    const int i = model.spec().ParameterIndex(name);
    if (i < 0) {
      throw InputError(OptionName(Field{.name = "lag_params", .flag = "--lag-param"}) + " " +
                       QuoteInput(name) + " is not a parameter of " + QuoteInput(model.name()) +
                       " (nsprc params lists them)");
    }
    analysis.lag_parameters.push_back(i);
  }
  auto run = StartRecord<CouplingRun>("coupling", model, options);
  StagedOutput stage(context);
  run.coupling = AnalyzeNetworkCoupling(*run.model, analysis, context.progress);
  if (run.coupling.interrupted) {
    run.status = {"interrupted", InterruptedStages(run)};
  } else if (!run.coupling.failed_instance.empty()) {
    const InstanceCycle& failed = run.coupling.instances.back();
    run.status = failed.cycle->ok() ? AdjointFailureStatus(*failed.iprc) : CycleFailureStatus(*failed.cycle);
    run.status.message = "instance " + QuoteInput(failed.name) + " alone: " + run.status.message;
  }
  for (const CouplingTermResult& term : run.coupling.terms) {
    if (!run.status.ok()) break;
    const auto bad = std::find_if(term.h.begin(), term.h.end(),
                                  [](double h) { return !std::isfinite(h); });
    if (bad == term.h.end()) continue;
    run.status = {"interaction_not_finite",
                  "coupling term " + QuoteInput(term.name) + ": H is not finite at lag " +
                      FormatNumber(run.coupling.lags[bad - term.h.begin()]) +
                      " (the term is not finite somewhere along the cycles); its locks are "
                      "meaningless"};
  }
  for (const CouplingTermResult& term : run.coupling.terms) {
    if (!run.status.ok() || term.Resolved()) continue;
    const bool by_states = term.state_error > term.quadrature_error;
    run.status = {"interaction_unresolved",
                  "coupling term " + QuoteInput(term.name) + ": H changes by " +
                      Significant(by_states ? term.state_error : term.quadrature_error, 2) +
                      (by_states ? " within the cycles' own errors"
                                 : " when its quadrature steps are halved") +
                      " (is the term singular on the cycles, such as a division by a state that "
                      "crosses zero?); its locks are meaningless"};
  }
  run.warning = StrongCouplingWarning(run.coupling);
  // A check that found no network cycle leaves its prediction unmeasured: the others are kept.
  for (const LockCheck& check : run.coupling.checks) {
    if (!run.status.ok() || check.status == "ok" || check.skipped()) continue;
    run.status = {"check_failed", "the check at coupling_scale " +
                                      FormatNumber(check.coupling_scale) + " (configuration " +
                                      std::to_string(check.configuration + 1) + "): " + check.status +
                                      (check.message.empty() ? "" : ": " + check.message)};
  }
  if (stage.active()) {
    run.output = stage.Commit(WriteCouplingOutput(
        stage.dir(), *run.model, run.coupling,
        {options.accuracy, run.status.code, run.status.message, run.warning},
        ProvenanceOf(*context.output, options)));
  }
  run.seconds = clock.Seconds();
  return run;
}

std::string CouplingRun::ResultsReport() const {
  const auto& [lags, instances, terms, pairs, checks] =
      std::tie(coupling.lags, coupling.instances, coupling.terms, coupling.pairs, coupling.checks);
  const bool pairs_are_network = coupling.pairs_are_network;
  std::ostringstream out;
  const ModelSpec& spec = model->spec();
  for (const InstanceCycle& i : instances) {
    if (!i.cycle->ok()) continue;
    out << model->name() << ": instance " << i.name << " alone: period "
        << WithUnit(Significant(i.cycle->period, 9, true), spec.time_unit)
        << (i.driven ? ", iPRC max |z . F - 1| " + Significant(i.iprc->max_normalization_error, 2) : "")
        << "\n";
  }
  for (const CouplingTermResult& t : terms) {
    if (!coupling.Tabulated(t.h)) {
      out << "  coupling " << t.name << " (" << instances[t.driver].name << " -> "
          << instances[t.driven].name << "): H not computed (interrupted)\n";
      continue;
    }
    double lo = t.h.empty() ? 0.0 : t.h[0], hi = lo;
    for (double v : t.h) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    out << "  coupling " << t.name << " (" << instances[t.driver].name << " -> "
        << instances[t.driven].name << "): H from " << Significant(lo, 4) << " to "
        << Significant(hi, 4) << " over " << lags.size() << " lags"
        << (t.zero_to_accuracy ? " (zero to within its error of " +
                                     Significant(t.state_error, 2) +
                                     ": the term vanishes on the cycles)"
                               : "")
        << "\n";
  }
  for (const PairLocking& p : pairs) {
    out << "  " << instances[p.second].name << " relative to " << instances[p.first].name << ": ";
    if (!coupling.Tabulated(p.drift)) {
      out << "drift and locked lags not computed (interrupted)\n";
      continue;
    }
    const bool finite = std::all_of(p.drift.begin(), p.drift.end(),
                                    [](double d) { return std::isfinite(d); });
    if (p.locks.empty() && !finite) {
      out << "no locked lag found (the drift is not finite at every lag)\n";
      continue;
    }
    if (p.locks.empty()) {
      out << (ZeroDrift(p.drift) ? "no locked lag (the drift is zero at every lag, to the cycles' "
                                   "accuracy: the pair is not coupled)\n"
                   : "no locked lag (the drift never crosses zero with a slope the cycles' "
                     "accuracy resolves: where the instances differ, their detuning exceeds "
                     "the coupling)\n");
      continue;
    }
    out << p.locks.size() << (p.locks.size() == 1 ? " locked lag:" : " locked lags:");
    for (const LockedLag& l : p.locks) {
      out << " " << Significant(l.lag, 6) << " (" << (l.stable() ? "stable" : "unstable")
          << ", slope " << Significant(l.slope, 3) << ")";
    }
    out << "\n";
  }
  if (!network_locks_done()) {
    out << "  note: each pair's lags leave out a second driver or a loop of drivers; the whole "
           "network's phase model was not run to its end (interrupted): its locks are unknown\n";
  } else if (!pairs_are_network) {
    const auto stable = std::count_if(coupling.network_locks.begin(), coupling.network_locks.end(),
                                      [](const NetworkLock& l) { return l.stable(); });
    out << "  note: each pair's lags leave out a second driver or a loop of drivers; the whole "
           "network's phase model has "
        << stable << (stable == 1 ? " stable lock" : " stable locks") << " and "
        << coupling.network_locks.size() - stable << " unstable, found from "
        << CountOf(coupling.starts_tried, "start") << " (" << coupling.starts_settled
        << " settled on a stable lock; one whose basin holds none is missed)\n";
    for (const NetworkLock& l : coupling.network_locks) {
      out << "  network lock (" << (l.stable() ? "stable" : "unstable") << "): phases";
      for (size_t i = 0; i < instances.size(); ++i) {
        if (std::isnan(l.phases[i])) continue;
        out << " " << instances[i].name << " " << Significant(l.phases[i], 6);
      }
      out << ", period " << WithUnit(Significant(l.period, 9, true), spec.time_unit)
          << (l.stable() ? ", slowest relaxation " : ", fastest growth ")
          << Significant(l.growth, 3) << " per period\n";
    }
  }
  for (const LagSensitivity& s : coupling.lag_sensitivities) {
    const PairLocking& p = pairs[s.pair];
    const std::string& name = spec.parameters[s.parameter].name;
    out << "  d lag / d " << name << " (" << instances[p.second].name << " relative to "
        << instances[p.first].name << ", at " << Significant(s.lag, 6)
        << (s.configuration >= 0 ? " in configuration " + std::to_string(s.configuration + 1)
                                 : std::string())
        << "): "
        << Significant(s.dlag_dp, 4) << " cycles"
        << (UnitSuffix(spec.parameters[s.parameter].unit).empty()
                ? std::string()
                : " per" + UnitSuffix(spec.parameters[s.parameter].unit));
    if (!std::isnan(s.measured_dlag_dp)) {
      out << ", measured on the network " << Significant(s.measured_dlag_dp, 4);
    }
    if (s.status != "ok") out << " (" << s.status << ")";
    out << "\n";
  }
  if (!options.lag_params.empty() && coupling.lag_sensitivities.empty() && ok()) {
    out << "  note: no lag sensitivity: there is no stable lock for a parameter to move\n";
  }
  if (!warning.empty()) out << "  warning: " << warning << "\n";
  for (const LockCheck& c : checks) {
    out << "  check: coupling_scale " << Significant(c.coupling_scale, 4) << ": ";
    if (c.skipped()) {
      out << c.message << "\n";
      continue;
    }
    out << "network cycle " << c.status;
    if (c.status == "ok") {
      out << ", lags";
      for (double m : c.measured) out << " " << Significant(m, 6);
      out << ", largest error " << Significant(c.error, 3) << " cycles";
    }
    out << "\n";
  }
  return out.str();
}

std::string CouplingRun::BriefReport() const {
  if (!ok()) return model->name() + ": coupling: " + StatusLine(*this);
  const auto& terms = coupling.terms;
  const auto& pairs = coupling.pairs;
  int stable = 0;
  for (const PairLocking& p : pairs) {
    for (const LockedLag& l : p.locks) stable += l.stable() ? 1 : 0;
  }
  return model->name() + ": coupling ok, " + std::to_string(terms.size()) + " terms, " +
         std::to_string(pairs.size()) + " pairs, " + std::to_string(stable) + " stable lags";
}

}  // namespace nsprc
