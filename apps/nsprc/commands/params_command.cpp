#include <iomanip>
#include <iostream>
#include <memory>

#include "command.h"
#include "model_arguments.h"

namespace nsprc::cli {

Command AddParamsCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "params", "List a model's states, parameters (name, value, unit, description) and choices");
  auto args = std::make_shared<ModelArguments>();
  args->AddTo(*command);
  return {command, [args](const Provenance&) {
            const auto model = LoadModel(args->Request());
            const ModelSpec& spec = model->spec();
            std::cout << spec.name << ": " << spec.title << "\n(time in " << spec.time_unit
                      << ")\n\nParameters:\n";
            for (int i = 0; i < model->num_parameters(); ++i) {
              const ParameterInfo& p = spec.parameters[i];
              std::cout << "  " << std::left << std::setw(10) << p.name << std::right
                        << std::setw(12) << model->parameters()[i] << "  " << std::left
                        << std::setw(13) << p.unit << p.description << "\n";
            }
            if (!spec.choices.empty()) std::cout << "\nChoices:\n";
            for (const auto& c : spec.choices) {
              std::string values;
              for (const auto& v : c.values) values += (values.empty() ? "" : "|") + v;
              std::cout << "  " << std::left << std::setw(10) << c.name << std::right
                        << std::setw(12) << model->choice(c.name) << "  " << std::left
                        << std::setw(13) << values << c.description << "\n";
            }
            std::cout << "\nStates:\n";
            for (int k = 0; k < model->num_states(); ++k) {
              const StateInfo& s = spec.states[k];
              std::cout << "  " << std::left << std::setw(10) << s.name << std::right
                        << std::setw(12) << model->InitialState()[k] << "  " << std::left
                        << std::setw(13) << s.unit << s.description << " (initial value)\n";
            }
            return kExitOk;
          }};
}

}  // namespace nsprc::cli
