#pragma once

// Binds an options struct's field list to CLI11 flags: each field becomes its flag, with its doc
// and default in --help, writing straight into the struct.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "nsprc/model/format.h"
#include "nsprc/model/option_fields.h"

namespace nsprc::cli {

class OptionBinder {
 public:
  explicit OptionBinder(CLI::App& command) : command_(command) {}

  void operator()(const Field& field, bool& value) {
    command_.add_flag(CommandLineFlag(field), value, std::string(field.doc));
  }
  void operator()(const Field& field, std::optional<double>& value) {
    Finish(field, command_.add_option_function<double>(
                      CommandLineFlag(field), [&value](const double& v) { value = v; },
                      std::string(field.doc)));
  }
  void operator()(const Field& field, double& value) {
    Finish(field, command_.add_option(CommandLineFlag(field), value, std::string(field.doc))
                      ->default_str(FormatNumber(value)));
  }
  void operator()(const Field& field, std::vector<std::string>& value) {
    Finish(field, command_.add_option(CommandLineFlag(field), value, std::string(field.doc)));
  }
  template <class T>  // int, long, std::string
  void operator()(const Field& field, T& value) {
    Finish(field, command_.add_option(CommandLineFlag(field), value, std::string(field.doc))
                      ->capture_default_str());
  }

 private:
  void Finish(const Field& field, CLI::Option* option) {
    if (!field.type_name.empty()) option->type_name(std::string(field.type_name));
    if (field.required) option->required();
  }

  CLI::App& command_;
};

template <class Options>
void BindOptions(CLI::App& command, Options& options) {
  OptionBinder binder(command);
  Options::Fields(options, binder);
}

}  // namespace nsprc::cli
