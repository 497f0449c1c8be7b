#include <iomanip>
#include <iostream>

#include "command.h"
#include "nsprc/api/model_catalogue.h"

namespace nsprc::cli {

Command AddModelsCommand(CLI::App& app) {
  auto* command = app.add_subcommand("models", "List the built-in models");
  return {command, [](const Provenance&) {
            for (const auto& m : CatalogueModels()) {
              std::cout << std::left << std::setw(16) << m.name << m.title << "\n";
            }
            return kExitOk;
          }};
}

}  // namespace nsprc::cli
