#include <iostream>
#include <memory>

#include "command.h"
#include "nsprc/io/atomic_file.h"
#include "nsprc/model/errors.h"
#include "nsprc/model_file/ode_import.h"

namespace nsprc::cli {
namespace {

struct ImportOdeArguments {
  std::string input;
  std::string output;
  std::string name;
  CLI::Option* output_option = nullptr;
};

int RunImportOde(const ImportOdeArguments& args) {
  if (args.output_option->count() > 0 && args.output.empty()) {
    throw InputError("-o needs a file name, got ''");
  }
  const OdeImport result = ImportOdeFile(args.input, args.name);
  if (args.output.empty()) {
    std::cout << result.toml;  // the notes are in it, as comments
    return kExitOk;
  }
  WriteFileAtomically(args.output, result.toml);
  std::cout << "wrote " << args.output << "\n";
  for (const auto& note : result.notes) std::cout << "note: " << note << "\n";
  return kExitOk;
}

}  // namespace

Command AddImportOdeCommand(CLI::App& app) {
  auto* command = app.add_subcommand("import-ode",
                                     "Convert an XPPAUT .ode file into an nsprc model file (TOML)");
  auto args = std::make_shared<ImportOdeArguments>();
  command->add_option("file", args->input, "The XPPAUT file, e.g. fhn.ode")
      ->required()
      ->type_name("FILE.ode");
  args->output_option =
      command
          ->add_option("-o,--output", args->output,
                       "Write the model file here (whole or not at all) instead of printing it")
          ->type_name("FILE.toml");
  command
      ->add_option("--name", args->name,
                   "The model's name: letters, digits, - and _ (default: the file's name "
                   "without .ode)")
      ->type_name("NAME");
  command->footer(
      "Converts parameters, numbers, initial values, differential equations, fixed quantities, "
      "functions, aux quantities (as definitions) and '@ total' (as t_end); other '@' options are "
      "ignored. Refused, with the file, line and column: time t, tables, noise, Markov "
      "variables, delays, sums, random numbers, flr, mod, == and !=, arrays, boundary conditions, "
      "global flags, Volterra and difference equations. XPPAUT files have no phase reference: "
      "the importer picks the first state crossing its initial value, rising; check it. The "
      "notes (what was chosen, defaulted or ignored) head the output as comments. See "
      "docs/model-files.md, section 'XPPAUT subset'. Bad input exits with status 2.");
  return {command, [args](const Provenance&) { return RunImportOde(*args); }};
}

}  // namespace nsprc::cli
