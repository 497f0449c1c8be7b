#include "nsprc/io/result_json.h"

#include <map>
#include <string>

namespace nsprc {

using Json = nlohmann::ordered_json;

Json AccuracyJson(const Accuracy& accuracy) {
  return {{"rtol", accuracy.rtol}, {"atol", accuracy.atol}};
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

}  // namespace nsprc
