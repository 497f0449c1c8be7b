#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "model_arguments.h"
#include "nsprc/api/sweep_merge.h"
#include "run_printer.h"

namespace nsprc::cli {

Command AddSweepMergeCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "sweep-merge",
      "Join the folders of a sweep's shards (nsprc sweep --shard K/N) into the sweep's own: "
      "sweep.csv, the iPRCs, summary.json and the plot, as a single run writes them; missing, "
      "repeated or foreign shards are refused, named");
  struct Arguments {
    std::vector<std::string> shards;
    OutArgument out;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("shards", args->shards, "The shards' folders, one per shard, in any order")
      ->required();
  args->out.AddTo(*command, "");
  args->out.option->description("The merged sweep's folder")->required();
  return {command, [args](const Provenance& provenance) {
            const std::vector<std::filesystem::path> folders(args->shards.begin(),
                                                             args->shards.end());
            RunPrinter printer("sweep-merge", "points");
            const SweepRun run =
                MergeSweepShards(folders, printer.Context({args->out.DirOr(""), provenance}));
            return printer.Finish(run);
          }};
}

}  // namespace nsprc::cli
