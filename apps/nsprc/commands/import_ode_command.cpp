#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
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

std::string ReadOdeFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + " is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + " cannot be read");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + " cannot be read");
  return text;
}

// The file's name without .ode, with '_' for each character a model name cannot have.
std::string DefaultModelName(const std::string& path) {
  std::string name = std::filesystem::path(path).stem().string();
  for (char& c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) c = '_';
  }
  return name.empty() ? "model" : name;
}

int RunImportOde(const ImportOdeArguments& args) {
  if (args.output_option->count() > 0 && args.output.empty()) {
    throw InputError("-o needs a file name, got ''");
  }
  const std::string text = ReadOdeFile(args.input);
  const OdeImport result = nsprc::ImportOde(
      text, args.input, args.name.empty() ? DefaultModelName(args.input) : args.name);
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
