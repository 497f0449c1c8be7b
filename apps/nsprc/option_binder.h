#pragma once

// Binds an options struct's field list to CLI11 flags: each field becomes its flag, with its doc
// and default in --help, writing straight into the struct.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "nsprc/model/errors.h"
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
    Finish(field, Repeatable(command_.add_option(CommandLineFlag(field), value,
                                                 std::string(field.doc))));
  }
  // Repeatable, the flags' numbers replacing the default list: --strength 1 --strength 0.1.
  void operator()(const Field& field, std::vector<double>& value) {
    std::string shown;
    for (double v : value) shown += (shown.empty() ? "" : " ") + FormatNumber(v);
    Finish(field, command_
                      .add_option_function<std::vector<double>>(
                          CommandLineFlag(field),
                          [&value](const std::vector<double>& numbers) { value = numbers; },
                          std::string(field.doc))
                      ->default_str(shown));
    Repeatable(command_.get_option(CommandLineFlag(field)));
  }
  // One flag, repeatable: --atol 1e-12 --atol Ca=1e-16.
  void operator()(const Field& field, NumberByName& value) {
    Finish(field, command_
                      .add_option_function<std::vector<std::string>>(
                          CommandLineFlag(field),
                          [field, &value](const std::vector<std::string>& texts) {
                            try {
                              ReadNumberByName(field, texts, value);
                            } catch (const InputError& e) {
                              throw CLI::ValidationError(e.what());
                            }
                          },
                          std::string(field.doc))
                      ->default_str(FormatNumber(value.all)));
    Repeatable(command_.get_option(CommandLineFlag(field)));  // after Finish: keeps its type
  }
  // A text that must say something when given: an empty one (--shard "", an unset shell
  // variable) would silently mean the default.
  void operator()(const Field& field, std::string& value) {
    CLI::Option* option =
        command_.add_option(CommandLineFlag(field), value, std::string(field.doc))
            ->capture_default_str();
    if (field.nonempty) {
      option->check(CLI::Validator(
          [](const std::string& text) {
            return text.empty() ? std::string("an empty value") : std::string();
          },
          "", "not empty"));
    }
    Finish(field, option);
  }
  template <class T>  // int, long
  void operator()(const Field& field, T& value) {
    Finish(field, command_.add_option(CommandLineFlag(field), value, std::string(field.doc))
                      ->capture_default_str());
  }

 private:
  // One value per flag, the flag repeated for more (--param a --param b), so that a list never
  // swallows the model name after it.
  static CLI::Option* Repeatable(CLI::Option* option) {
    return option->expected(1)->allow_extra_args(false)->multi_option_policy(
        CLI::MultiOptionPolicy::TakeAll);
  }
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
