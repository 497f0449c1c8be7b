#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model_file/file_model.h"

namespace nsprc::cli {

Command AddCheckCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "check",
      "Read a model file or network file and print what the loader understood: states, parameters, choices, each "
      "switching surface found in the equations (kink or jump, its function and where it came "
      "from), walls and the phase reference. Errors name file:line:column (exit 2)");
  auto file = std::make_shared<std::string>();
  command->add_option("file", *file, "The model or network file (.toml; see docs/model-files.md and docs/networks.md)")
      ->required();
  return {command, [file](const Provenance&) {
            if (!IsModelFilePath(*file)) {
              throw InputError("check reads a model file (a path ending in .toml), got " +
                               QuoteInput(*file));
            }
            if (IsNetworkFile(*file)) {
              const model_file::CompiledNetwork network = CompileNetworkFile(*file);
              ModelFromCompiled(network.composite);  // as every command builds it
              std::cout << DescribeCompiledNetwork(network) << "ok: " << *file
                        << " is a valid network file\n";
              return kExitOk;
            }
            const model_file::CompiledModel model = CompileModelFile(*file);
            ModelFromCompiled(model);  // the model builds as every command would build it
            std::cout << DescribeCompiledModel(model) << "ok: " << *file
                      << " is a valid model file\n";
            return kExitOk;
          }};
}

}  // namespace nsprc::cli
