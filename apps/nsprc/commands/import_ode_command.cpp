#include <filesystem>
#include <iostream>
#include <memory>

#include "command.h"
#include "nsprc/io/atomic_file.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/model_file/ode_import.h"

namespace nsprc::cli {
namespace {

struct ImportOdeArguments {
  std::string input;
  std::string output;
  std::string name;
  CLI::Option* output_option = nullptr;
  CLI::Option* name_option = nullptr;
};

// Where -o writes: through a symbolic link to its file, never over a folder, a device or the
// .ode file itself (checked before the conversion, so that bad input exits 2 at once).
std::filesystem::path OutputFile(const ImportOdeArguments& args) {
  std::error_code ec;
  std::filesystem::path out = args.output;
  for (int links = 0; links < 40 && std::filesystem::is_symlink(out, ec); ++links) {
    const std::filesystem::path target = std::filesystem::read_symlink(out, ec);
    out = target.is_absolute() ? target : out.parent_path() / target;
  }
  const std::filesystem::file_status status = std::filesystem::status(out, ec);
  if (!std::filesystem::exists(status)) return out;
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError("-o " + QuotePath(args.output) + " exists and is not a regular file");
  }
  if (std::filesystem::equivalent(out, args.input, ec)) {
    throw InputError("-o " + QuotePath(args.output) +
                     " is the .ode file being imported: give another name");
  }
  return out;
}

int RunImportOde(const ImportOdeArguments& args) {
  if (args.output_option->count() > 0 && args.output.empty()) {
    throw InputError("-o needs a file name, got ''");
  }
  // The library reads an empty name as "the default": given, it is a mistake, not a request.
  if (args.name_option->count() > 0 && args.name.empty()) {
    throw InputError("--name needs a model name, got ''");
  }
  const std::filesystem::path out = args.output.empty() ? "" : OutputFile(args);
  const OdeImport result = ImportOdeFile(args.input, args.name);
  if (result.toml.size() > kLargestModelFile) {
    throw InputError(args.input + ": the converted model file would be larger than 4 MB, more "
                     "than a model file may be");
  }
  // The converted text must load: what the converter passes and the loader refuses (a guard that
  // is not smooth, too deep a nesting, too large a file) is reported now, not by a later check.
  const std::string converted = args.input + " converted";
  try {
    CompileModelText(result.toml, converted);
  } catch (const InputError& e) {
    throw InputError(AtOdeStatement(result, converted, e.what()) +
                     " (in the model file converted from " + args.input + ")");
  }
  if (args.output.empty()) {
    std::cout << result.toml;  // the notes are in it, as comments
    return kExitOk;
  }
  WriteFileAtomically(out, result.toml);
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
  args->name_option =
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
      "'global 0' (resets both ways; 'global 1' and 'global -1' become resets), Volterra and "
      "difference equations. XPPAUT files have no phase reference: the importer picks the first "
      "state crossing its initial value, rising; check it. The "
      "notes (what was chosen, defaulted or ignored) head the output as comments. See "
      "docs/model-files.md, section 'XPPAUT subset'. Bad input exits with status 2.");
  return {command, [args](const Provenance&) { return RunImportOde(*args); }};
}

}  // namespace nsprc::cli
