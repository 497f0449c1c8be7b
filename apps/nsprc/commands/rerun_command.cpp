#include <filesystem>
#include <memory>

#include "command.h"
#include "model_arguments.h"
#include "nsprc/api/rerun.h"
#include "run_printer.h"

namespace nsprc::cli {

Command AddRerunCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "rerun",
      "Repeat a run from its summary.json: the same model, parameter values, choices and "
      "options, so that it writes the same result files");
  struct Arguments {
    std::string summary;
    OutArgument out;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("summary", args->summary, "A summary.json written by nsprc")->required();
  args->out.AddTo(*command, "the summary's own folder");
  return {command, [args](const Provenance& provenance) {
            const std::filesystem::path summary(args->summary);
            const std::filesystem::path own = summary.parent_path();
            const std::filesystem::path dir = args->out.DirOr(own.empty() ? "." : own.string());
            RunPrinter printer("rerun", "items");
            const auto run = Rerun(summary, printer.Context({dir, provenance}));
            return printer.Finish(*run);
          }};
}

}  // namespace nsprc::cli
