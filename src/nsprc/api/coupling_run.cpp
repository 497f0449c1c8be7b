#include "nsprc/api/coupling_run.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "nsprc/api/cycle_run.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/api/report_text.h"
#include "nsprc/io/coupling_output.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model/network.h"

namespace nsprc {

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
    run.status = {"interrupted",
                  "interrupted: " + std::to_string(run.coupling.instances.size()) +
                      " instances' cycles, " +
                      (run.coupling.pairs.empty() ? std::string("no locks")
                                                  : std::string("the locks")) +
                      " and " + std::to_string(run.coupling.checks.size()) +
                      " checks were done; what follows is missing"};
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
  // A check that found no network cycle leaves its prediction unmeasured: the others are kept.
  for (const LockCheck& check : run.coupling.checks) {
    if (!run.status.ok() || check.status == "ok") continue;
    run.status = {"check_failed", "the check at coupling_scale " +
                                      FormatNumber(check.coupling_scale) + " (configuration " +
                                      std::to_string(check.configuration) + "): " + check.status +
                                      (check.message.empty() ? "" : ": " + check.message)};
  }
  if (stage.active()) {
    run.output = stage.Commit(WriteCouplingOutput(
        stage.dir(), *run.model, run.coupling,
        {options.accuracy, run.status.code, run.status.message},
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
  if (!pairs_are_network) {
    const auto stable = std::count_if(coupling.network_locks.begin(), coupling.network_locks.end(),
                                      [](const NetworkLock& l) { return l.stable(); });
    out << "  note: each pair's lags leave out a second driver or a loop of drivers; the whole "
           "network's phase model has "
        << stable << (stable == 1 ? " stable lock" : " stable locks") << " and "
        << coupling.network_locks.size() - stable << " unstable\n";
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
        << instances[p.first].name << ", at " << Significant(s.lag, 6) << "): "
        << Significant(s.dlag_dp, 4) << " cycles per " << spec.parameters[s.parameter].unit;
    if (!std::isnan(s.measured_dlag_dp)) {
      out << ", measured on the network " << Significant(s.measured_dlag_dp, 4);
    }
    if (s.status != "ok") out << " (" << s.status << ")";
    out << "\n";
  }
  for (const LockCheck& c : checks) {
    out << "  check: coupling_scale " << Significant(c.coupling_scale, 4) << ": network cycle "
        << c.status;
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
