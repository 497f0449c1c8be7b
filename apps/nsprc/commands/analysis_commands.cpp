// One subcommand per analysis: MODEL, --params, --set, the analysis' own options (from its field
// list), --out; the run is one api call, then the report and the exit code.

#include <memory>
#include <string>

#include "command.h"
#include "model_arguments.h"
#include "nsprc/api/analyses.h"
#include "option_binder.h"
#include "run_printer.h"

namespace nsprc::cli {
namespace {

// Options that name their run's folder (a sweep's shard has its own).
template <class Options>
concept NamesItsFolder = requires(const Options& o) { o.FolderName(std::string()); };

template <class Options>
std::string DefaultFolder(const HybridModel& model, const Options& options) {
  if constexpr (NamesItsFolder<Options>) {
    return "nsprc-out/" + options.FolderName(model.name());
  } else {
    return "nsprc-out/" + model.name();
  }
}

template <class Options, class Run>
Command AddAnalysisCommand(CLI::App& app, const Analysis<Options, Run>& analysis) {
  struct Arguments {
    ModelArguments model;
    Options options;
    OutArgument out;
  };
  auto* command = app.add_subcommand(analysis.name, analysis.description);
  auto args = std::make_shared<Arguments>();
  args->model.AddTo(*command, analysis.default_model);
  BindOptions(*command, args->options);
  args->out.AddTo(*command, NamesItsFolder<Options>
                                 ? "nsprc-out/MODEL; a shard's nsprc-out/MODEL-shard-K-of-N"
                                 : "nsprc-out/MODEL");
  return {command, [args, analysis](const Provenance& provenance) {
            const ModelRequest request = args->model.Request();
            CheckModelRequest(args->options, request);
            const auto model = LoadModel(request);
            RunPrinter printer(analysis.name, analysis.progress_unit);
            const Run run = analysis.run(
                *model, args->options,
                printer.Context({args->out.DirOr(DefaultFolder(*model, args->options)),
                                 provenance}));
            return printer.Finish(run);
          }};
}

}  // namespace

std::vector<Command> AddAnalysisCommands(CLI::App& app) {
  std::vector<Command> commands;
  VisitAnalyses([&](const auto& analysis) { commands.push_back(AddAnalysisCommand(app, analysis)); });
  return commands;
}

}  // namespace nsprc::cli
