#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

struct BuiltinModel {
  std::string name;  // as typed on the command line
  std::string title;
  std::unique_ptr<HybridModel> (*make)();
};

const std::vector<BuiltinModel>& BuiltinModels();
// Throws InputError naming the unknown model and listing the known ones.
std::unique_ptr<HybridModel> MakeBuiltinModel(std::string_view name);

}  // namespace nsprc
