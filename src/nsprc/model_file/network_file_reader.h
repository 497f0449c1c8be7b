#pragma once

// Reads a network file's TOML (docs/networks.md): the instances, each a model (a built-in name
// or a model file, read through `read_model`) with its own parameter values, choices and
// initial state; the network's parameters and definitions; the coupling terms. Errors name
// file:line:column.

#include <functional>
#include <string>
#include <string_view>

#include "nsprc/model_file/model_builder.h"

namespace nsprc::model_file {

inline constexpr const char* kNetworkFormatVersion = "nsprc-network 1";

// The parts of the model named `model` in the network file `network_file` (a built-in name or a
// path relative to the network file's folder). Throws InputError.
using ModelPartsSource =
    std::function<ModelParts(const std::string& model, const std::string& network_file)>;

NetworkParts ReadNetworkParts(std::string_view text, const std::string& file,
                              const ModelPartsSource& read_model);

// The `format` key of a TOML file ("" if it has none): tells a model file from a network file.
// A syntax error is an InputError at its place.
std::string FileFormat(std::string_view text, const std::string& file);
// A network's format, of this version or another ("nsprc-network 2" is a network that this
// version cannot read, not a model file).
inline bool IsNetworkFormat(const std::string& format) { return format.starts_with("nsprc-network"); }

}  // namespace nsprc::model_file
