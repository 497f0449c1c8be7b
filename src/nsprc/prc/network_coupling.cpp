#include "nsprc/prc/network_coupling.h"

#include "nsprc/prc/internal/network_stages.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "nsprc/model/network.h"
#include "nsprc/prc/connected_groups.h"
#include "nsprc/prc/parallel_for.h"

namespace nsprc {
namespace network_internal {
namespace {

// The term's quadrature_error and state_error, and whether its H is zero to that accuracy.
void CheckQuadrature(const InteractionQuadrature& quadrature, const std::vector<double>& lags,
                     const Accuracy& accuracy, const std::vector<InstanceCycle>& instances,
                     int threads, CouplingTermResult& term) {
  const int n = static_cast<int>(lags.size());
  std::vector<double> change(kQuadratureCheckLags);
  ParallelFor(kQuadratureCheckLags, threads, [&](int, int q) {
    const int i = q * n / kQuadratureCheckLags;
    change[q] = std::abs(term.h[i] - quadrature.AtHalvedSteps(lags[i]));
  });
  term.quadrature_error = *std::max_element(change.begin(), change.end());
  auto atol = [&](int instance) {
    const InstanceCycle& c = instances[instance];
    const std::vector<double> v =
        StateAbsoluteTolerances(c.model->spec(), AccuracyForInstance(accuracy, c.name));
    return Vector(Eigen::Map<const Vector>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  term.state_error = quadrature.StateErrorFloor(accuracy.rtol, atol(term.driven), atol(term.driver));
  double largest = 0.0;
  for (double h : term.h) largest = std::max(largest, std::abs(h));  // NaN: not zero
  const bool finite = std::all_of(term.h.begin(), term.h.end(), [](double h) { return std::isfinite(h); });
  // Both H and its quadrature's change within the states' error: a singular term's quadrature
  // changes by more.
  if (finite && largest <= kZeroMargin * term.state_error &&
      term.quadrature_error <= term.state_error && term.state_error <= kStateErrorCeiling) {
    term.zero_to_accuracy = true;
    std::fill(term.h.begin(), term.h.end(), 0.0);
  }
}

// Everything after the instances' own cycles and iPRCs, stage by stage (stop_here between them).
void AnalyzePrepared(const HybridModel& composite, const NetworkCouplingOptions& options,
                     const std::function<void(int, int)>& progress,
                     const std::function<void()>& stop_here, Prepared& prepared) {
  const NetworkView* view = composite.network();
  NetworkCoupling& out = prepared.coupling;
  const std::vector<InteractionQuadrature>& terms = prepared.terms;
  const int count = static_cast<int>(view->couplings().size());
  const int phase_model =
      out.pairs_are_network ? 0 : kNetworkLockStarts * (options.stable_locks_only ? 1 : 2);
  const int total = count + phase_model + (options.check ? 1 : 0);
  std::vector<std::vector<double>> tables(count);  // before the checks zero any
  for (int k = 0; k < count; ++k) {
    const int twin = prepared.same_as[k];
    tables[k] = twin == k ? InteractionFunction(terms[k], out.lags, options.threads) : tables[twin];
    out.terms[k].h = tables[k];
    if (!options.coarse_quadrature) {
      CheckQuadrature(terms[k], out.lags, options.cycle.simulation.accuracy, out.instances,
                      options.threads, out.terms[k]);
    }
    if (progress) progress(k + 1, total);
    stop_here();
  }
  FindPairs(out, terms, prepared.same_as, options.lock_tolerance, options.stable_locks_only,
            options.threads);
  stop_here();
  if (!out.pairs_are_network) {
    // Newton on H with central differences: below 1e-9 the quadrature's own error decides.
    NetworkLockSearch search;
    out.network_locks = FindNetworkLocks(
        PhaseModelOf(out, terms), std::max(options.lock_tolerance, 1e-9),
        options.stable_locks_only, [&](int done, int) {
          if (progress) progress(count + done, total);
        }, &search);
    out.starts_tried = search.starts_tried;
    out.starts_settled = search.starts_settled;
    out.network_locks_done = true;
  }
  stop_here();
  if (options.check) CheckLocks(out, composite, options.cycle, options.check_strengths, terms);
  stop_here();
  FindLagSensitivities(out, composite, options, terms);
  stop_here();  // it may have stopped one of its cycle searches
  if (progress && total > count) progress(total, total);
}

}  // namespace

}  // namespace network_internal

using namespace network_internal;

bool LockCheck::skipped() const { return status == kNoLockPredicted; }

bool CouplingTermResult::Resolved() const {
  double largest = 0.0;
  for (double v : h) largest = std::max(largest, std::abs(v));
  // Within the states' own error the quadrature is as good as the cycles allow.
  if (zero_to_accuracy) return true;
  if (!(state_error <= std::max(kQuadratureTolerance * largest, kStateErrorCeiling))) return false;
  return !(quadrature_error > std::max(kQuadratureTolerance * largest, state_error));
}

NetworkCoupling AnalyzeNetworkCoupling(const HybridModel& composite,
                                       const NetworkCouplingOptions& options,
                                       const std::function<void(int, int)>& progress) {
  const NetworkView* view = composite.network();
  if (view == nullptr || view->couplings().empty()) {
    throw std::logic_error("AnalyzeNetworkCoupling: the model shows no network with coupling terms");
  }
  Prepared prepared;
  NetworkCoupling& out = prepared.coupling;
  for (int i = 0; i < options.lags; ++i) out.lags.push_back(static_cast<double>(i) / options.lags);
  const auto& stop = options.cycle.simulation.stop_requested;
  const auto stop_here = [&] {
    if (stop && stop()) throw Interrupted();
  };
  try {
    const bool prepared_all = Prepare(composite, options, prepared);
    stop_here();  // an instance's cycle search it stopped is no failure of that instance
    if (prepared_all) AnalyzePrepared(composite, options, progress, stop_here, prepared);
  } catch (const Interrupted&) {
    out.interrupted = true;
    out.failed_instance.clear();
    // An instance whose cycle the interrupt stopped failed nothing; lag sensitivities, the last
    // stage, are kept whole or not (a check it stopped was never kept: MeasuredLags).
    if (!out.instances.empty() && !out.instances.back().cycle->ok()) out.instances.pop_back();
    out.lag_sensitivities.clear();
  }
  return std::move(out);
}

std::vector<std::vector<int>> CoupledGroups(const NetworkView& network) {
  std::vector<std::pair<int, int>> links;
  for (const CouplingTermInfo& c : network.couplings()) links.emplace_back(c.driven, c.driver);
  return ConnectedGroups(static_cast<int>(network.instances().size()), links);
}

std::string SeparateGroupsNote(const HybridModel& model) {
  if (model.network() == nullptr) return "";
  const auto groups = CoupledGroups(*model.network());
  if (groups.size() < 2) return "";
  std::string text = "; no coupling term connects the instances' groups";
  for (const std::vector<int>& group : groups) {
    text += &group == &groups.front() ? " {" : ", {";
    for (int i : group) {
      text += (i == group.front() ? "" : ", ") + model.network()->instances()[i].name;
    }
    text += "}";
  }
  return text +
         ": their relative phases are neutral, so the network has no isolated cycle (analyze each "
         "group as a network, or a model, of its own)";
}

}  // namespace nsprc
