#include "nsprc/io/run_summary.h"

#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

#include "nsprc/io/internal/json_text.h"
#include "nsprc/model/errors.h"

namespace nsprc {
namespace {

using Json = nlohmann::json;

OptionValue ToOptionValue(const Json& value, const std::string& where) {
  if (value.is_null()) return std::monostate{};
  if (value.is_boolean()) return value.get<bool>();
  if (value.is_number_unsigned() && value.get<unsigned long>() > std::numeric_limits<long>::max()) {
    throw InputError(where + " is beyond the range of an integer");
  }
  if (value.is_number_integer()) return value.get<long>();
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) return value.get<std::string>();
  if (value.is_array() && !value.empty() && value.front().is_number()) {
    std::vector<double> items;
    for (const Json& item : value) {
      if (!item.is_number()) throw InputError(where + " must be a list of numbers");
      items.push_back(item.get<double>());
    }
    return items;
  }
  if (value.is_array()) {
    std::vector<std::string> items;
    for (const Json& item : value) {
      if (!item.is_string()) throw InputError(where + " must be a list of strings or numbers");
      items.push_back(item.get<std::string>());
    }
    return items;
  }
  throw InputError(where + " must be a number, a string, true/false, null or a list");
}

}  // namespace

RunInputs ReadRunInputs(const std::filesystem::path& path) {
  const std::string where = "file '" + path.string() + "'";
  const std::string text = ReadInputFile(path, where);
  return RunInputsFromText(text, where);
}

RunInputs RunInputsFromText(const std::string& text, const std::string& where) {
  const Json document = ParseJsonText(text, where);
  const auto field = [&](const char* key, bool (Json::*is)() const, const char* what) -> const Json& {
    if (!document.is_object() || !document.contains(key) || !(document.at(key).*is)()) {
      throw InputError(where + " is not a summary.json of nsprc: no \"" + key + "\" (" + what + ")");
    }
    return document.at(key);
  };
  RunInputs inputs;
  inputs.result = field("result", &Json::is_string, "the analysis").get<std::string>();
  CheckNameLength(inputs.result, where);
  inputs.model = field("model", &Json::is_string, "the model").get<std::string>();
  CheckNameLength(inputs.model, where);
  if (document.contains("model_file")) {  // a model read from a file is read again from it
    inputs.model = field("model_file", &Json::is_string, "the model file").get<std::string>();
    if (inputs.model.size() > 4096) throw InputError(where + ": the model file's path is too long");
  }
  if (document.contains("model_digest")) {
    inputs.model_digest = field("model_digest", &Json::is_string, "the model's digest").get<std::string>();
    CheckNameLength(inputs.model_digest, where);
  }
  for (const auto& [name, entry] :
       field("parameters", &Json::is_object, "the parameter values").items()) {
    CheckNameLength(name, where);
    const Json* value = entry.is_object() && entry.contains("value") ? &entry.at("value") : &entry;
    if (!value->is_number()) {
      throw InputError(where + ": parameter '" + name + "' has no numeric value");
    }
    inputs.parameters.emplace_back(name, value->get<double>());
  }
  for (const auto& [name, value] : field("choices", &Json::is_object, "the choices").items()) {
    CheckNameLength(name, where);
    if (!value.is_string()) throw InputError(where + ": choice '" + name + "' must be a string");
    CheckNameLength(value.get_ref<const std::string&>(), where);
    inputs.choices.emplace_back(name, value.get<std::string>());
  }
  for (const auto& [name, value] : field("options", &Json::is_object, "the options").items()) {
    CheckNameLength(name, where);
    inputs.options.push_back({name, ToOptionValue(value, where + ": option '" + name + "'")});
  }
  return inputs;
}

}  // namespace nsprc
