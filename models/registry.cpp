#include "models/registry.h"

#include "models/sns_hip/sns_hip.h"
#include "models/square_walls/square_walls.h"
#include "models/stuart_landau/stuart_landau.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {

const std::vector<BuiltinModel>& BuiltinModels() {
  static const std::vector<BuiltinModel> models = {
      {"sns-hip", "SNS half-center CPG driving a DC hip motor (Fitzpatrick et al.)", &MakeSnsHip},
      {"stuart-landau", "Stuart-Landau oscillator, closed-form iPRC", &MakeStuartLandau},
      {"square-walls", "Rotating field in a square with four hard walls (Wang et al.)",
       &MakeSquareWalls},
  };
  return models;
}

std::unique_ptr<HybridModel> MakeBuiltinModel(std::string_view name) {
  std::string known;
  for (const auto& m : BuiltinModels()) {
    if (m.name == name) return m.make();
    known += (known.empty() ? "" : ", ") + m.name;
  }
  // A model's text given where its name or file goes (a Python user's likeliest slip).
  const bool text = name.find('\n') != std::string_view::npos || name.find('=') != std::string_view::npos;
  throw InputError("unknown model " + QuoteInput(name) + " (known: " + known +
                   ", sns-chain-N, or a model file" +
                   (text ? "; that looks like a model's text: save it as a .toml file and give its name)"
                         : ")"));
}

}  // namespace nsprc
