#pragma once

// Models read from model files (docs/model-files.md) behind the same HybridModel interface as the
// compiled ones, with exact derivatives: the tapes are evaluated on AutoDiff scalars.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/model_file/model_builder.h"

namespace nsprc {

// Whether a model argument names a file rather than a built-in model: it ends in ".toml" or
// ".ode" or contains a '/'.
bool IsModelFilePath(std::string_view name_or_path);
// Whether a file name ends in ".ode" (any case): an XPPAUT file, which ReadModelFileText refuses
// with how to convert it (nsprc import-ode).
bool IsXppautFileName(std::string_view name);

// The model in `text`, read from `file` (the name used in messages). Throws InputError
// "file:line:column: message".
model_file::CompiledModel CompileModelText(std::string_view text, const std::string& file);
std::unique_ptr<HybridModel> ModelFromText(std::string_view text, const std::string& file);
// The same from a file on disk; a missing or unreadable file is an InputError naming it. A
// network file gives its composite model.
model_file::CompiledModel CompileModelFile(const std::string& path);
std::unique_ptr<HybridModel> LoadModelFile(const std::string& path);
std::unique_ptr<HybridModel> ModelFromCompiled(model_file::CompiledModel compiled);

// A network file (docs/networks.md): instances of models and the coupling terms between them,
// as one composite model (states "hip.U1", ...) with each instance's place in it. Instance
// models are built-in names or model files relative to the network file's folder.
model_file::CompiledNetwork CompileNetworkText(std::string_view text, const std::string& file);
model_file::CompiledNetwork CompileNetworkFile(const std::string& path);
// The composite model, which shows the network (HybridModel::network()).
std::unique_ptr<HybridModel> ModelFromNetwork(model_file::CompiledNetwork network);
// Whether the file at `path` is a network file (its format key says so); false if unreadable.
bool IsNetworkFile(const std::string& path);

// A model file's or network file's text; a missing, unreadable or oversized file, or an XPPAUT
// file, is an InputError naming it.
// A model file's largest accepted size (4 MB): far above any real model, small enough to parse
// at once.
inline constexpr std::uintmax_t kLargestModelFile = 4 << 20;
std::string ReadModelFileText(const std::string& path);

// What the loader understood, as `nsprc check` prints it: states, parameters, choices, each
// surface with its kind, function and origin, walls, the phase reference.
std::string DescribeCompiledModel(const model_file::CompiledModel& model);
// The same for a network: its composite model, then its instances and coupling terms.
std::string DescribeCompiledNetwork(const model_file::CompiledNetwork& network);

}  // namespace nsprc
