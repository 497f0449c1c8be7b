#include "nsprc/io/internal/result_json.h"

#include <map>
#include <string>

#include "nsprc/io/internal/summary_json.h"

namespace nsprc {

using Json = nlohmann::ordered_json;

Json AccuracyJson(const Accuracy& accuracy) {
  const NumberByName& atol = accuracy.atol;
  return {{"rtol", accuracy.rtol},
          {"atol", atol.by_name.empty() ? Json(atol.all) : Json(atol.Texts())}};
}

Json CountsJson(const SimulationCounters& c) {
  return {{"steps", c.steps},
          {"rhs_evaluations", c.rhs_evaluations},
          {"jacobian_evaluations", c.jacobian_evaluations},
          {"root_function_evaluations", c.root_evaluations},
          {"restarts", c.restarts},
          {"events", c.events}};
}

Json EventsByKindJson(const std::vector<Event>& events) {
  std::map<std::string, int> by_kind;  // keys in a stable (sorted) order
  for (const Event& e : events) by_kind[ToString(e.kind)] += 1;
  return by_kind;
}

Json ComplexJson(std::complex<double> value) {
  return {{"re", value.real()}, {"im", value.imag()}, {"abs", std::abs(value)}};
}

Json ComplexListJson(const std::vector<std::complex<double>>& values) {
  Json out = Json::array();
  for (const auto& v : values) out.push_back(ComplexJson(v));
  return out;
}

Json CycleDiagnosticsJson(const LimitCycle& cycle) {
  return {{"trivial_multiplier_error", cycle.trivial_multiplier_error},
          {"closure_residual", cycle.closure_residual},
          {"newton_iterations", cycle.newton_iterations}};
}

Json ClearancesJson(const ModelSpec& spec, const LimitCycle& cycle) {
  Json out = Json::array();
  for (const Clearance& c : cycle.clearances) {
    const bool surface = c.kind == Clearance::Kind::kSurface;
    out.push_back({{"kind", surface ? "surface" : "wall"},
                   {"name", surface ? spec.surfaces[c.index].name : spec.walls[c.index].name},
                   {"distance", c.distance},
                   {"t", c.t},
                   {"threshold", c.threshold},
                   {"near_grazing", c.near_grazing()}});
  }
  return out;
}

Json IprcDiagnosticsJson(const Iprc& iprc) {
  return {{"max_normalization_error", iprc.max_normalization_error},
          {"periodicity_error", iprc.periodicity_error},
          {"trivial_multiplier_error", iprc.trivial_multiplier_error},
          {"eigenvector_error", iprc.eigenvector_error},
          {"warning", iprc.warning},
          {"max_sliding_constraint", iprc.max_sliding_constraint}};
}

Json BruteForceOptionsJson(const BruteForceOptions& options) {
  return {{"phases", options.phases},
          {"eps_rel", options.eps_rel},
          {"settle_periods", options.settle_periods},
          {"central", options.central},
          {"threads", options.threads}};
}

Json BruteForceRunJson(const ModelSpec& spec, const BruteForceIprc& bruteforce) {
  Json out = {{"eps", StateObject(spec, bruteforce.eps)},
              {"simulations", bruteforce.simulations},
              {"periods_integrated", bruteforce.periods_integrated},
              {"unsettled", bruteforce.unsettled},
              {"failed", bruteforce.failed}};
  if (!bruteforce.first_failure.empty()) out["first_failure"] = bruteforce.first_failure;
  out["threads"] = bruteforce.threads;
  if (bruteforce.interrupted) {
    out["interrupted"] = true;
    out["phases_done"] = bruteforce.phases_done;
  }
  return out;
}


nlohmann::ordered_json PlotJson(const PlotResult& plot, const std::string& name) {
  return plot.rendered ? nlohmann::ordered_json(name + ".png")
                       : nlohmann::ordered_json(plot.message);
}

}  // namespace nsprc
