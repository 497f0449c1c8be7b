#pragma once

// The model files of the built-in models, compiled into the library: a network file names its
// instances' models as `nsprc models` lists them, and builds them from these files.

#include <string_view>
#include <vector>

namespace nsprc::model_file {

struct BuiltinModelFile {
  std::string_view name;  // as `nsprc models` lists it
  std::string_view path;  // in the source tree, for messages
  std::string_view text;
};

const std::vector<BuiltinModelFile>& BuiltinModelFiles();
// nullptr if `name` has no model file.
const BuiltinModelFile* FindBuiltinModelFile(std::string_view name);

}  // namespace nsprc::model_file
