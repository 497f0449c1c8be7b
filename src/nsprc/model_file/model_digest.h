#pragma once

// A digest of what a compiled model computes: its programs (field, surfaces, walls, resets,
// initial state), the names and kinds they are read by, each state's own tolerance and the
// default run time. The programs' constants are folded by the C library at load, so machines
// should run one build of nsprc (as the sweep's merge asks anyway). Two files with the same digest define
// the same model whatever their paths, comments or docs; runs record it, so that a sweep's shards
// or a rerun computed from an edited file are told apart.

#include <string>

#include "nsprc/model_file/model_builder.h"

namespace nsprc::model_file {

// 16 hex digits (64-bit FNV-1a): an identity, not a security measure.
std::string DefinitionDigest(const CompiledModel& model);

}  // namespace nsprc::model_file
