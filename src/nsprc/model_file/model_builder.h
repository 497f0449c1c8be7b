#pragma once

// Turns a model file's parts (read from TOML by model_file_reader) into a model: resolves names,
// inlines definitions and functions, finds the switching surfaces in the expressions, checks the
// walls, and compiles the field, surfaces, walls and initial state into tapes.

#include <string>
#include <vector>

#include "nsprc/model/model_spec.h"
#include "nsprc/model/network.h"
#include "nsprc/model_file/expression_graph.h"
#include "nsprc/model_file/source_text.h"
#include "nsprc/model_file/tape.h"

namespace nsprc::model_file {

// A reset: where `guard` crosses zero in `direction`, the states `set` names jump to new values,
// expressions of the state before the reset and the parameters (the others keep theirs).
struct ResetParts {
  std::string name;
  std::string doc;
  SourceText guard;
  int direction = +1;
  SourceText set;  // lines STATE = EXPR
};

// What the TOML gives, before the equations are understood.
struct ModelParts {
  ModelSpec spec;                  // states, parameters, choices, walls' names; no surfaces yet
  std::vector<SourceText> init;    // per state: an expression of parameters (empty: 0)
  SourceText equations;
  std::vector<std::vector<SourceText>> choice_equations;  // [choice][value]: definitions
  std::vector<SourceText> wall_c;                         // per wall
  std::vector<std::pair<std::string, std::string>> surface_docs;  // definition name, doc
  std::vector<SourceText> surface_doc_places;                     // where each was given
  std::vector<ResetParts> resets;
  SourceText phase_surface;  // empty if the phase is a liftoff or a reset
  int phase_direction = +1;
  std::string phase_liftoff;
  std::string phase_reset;  // the name of a reset: phase zero just after it
  // The name of a surface: phase zero where sliding along it ends, into the side phase_direction.
  std::string phase_sliding_exit;
  SourceText phase_place;  // the [phase] table, for errors
};

// A model as the loader understood it: its spec (surfaces included) and its programs.
struct CompiledModel {
  ModelSpec spec;
  std::vector<std::string> surface_origins;  // per surface: "file:line:column" of its first use
  std::vector<std::string> init_origins;     // per state: "file:line:column" of its init, or empty
  std::vector<std::string> surface_functions;  // per surface: g as text
  std::vector<std::string> notes;              // for `nsprc check`: unused definitions, ...
  Tape field;
  std::vector<Tape> surfaces;
  // The same programs in other cuts: every surface in one (a step's root check), and each
  // entry of the field on its own (a wall's push reads a few).
  Tape all_surfaces;
  std::vector<Tape> field_rows;
  std::vector<Tape> walls;
  // Per surface: a reset guard's map (n outputs, the new state); empty for the other surfaces.
  std::vector<Tape> resets;
  std::vector<std::string> reset_maps;  // per surface: the map as text ("x = x_r"), or empty
  Tape init;  // parameters -> initial state
};

// Throws InputError "file:line:column: message" for anything wrong in the parts.
CompiledModel BuildModel(ModelParts parts);

// " (did you mean 'x' or 'y'?)" for a misspelt name, or "".
std::string DidYouMean(const std::string& name, const std::vector<std::string>& known);

// Why `name` cannot be declared (a state, parameter, choice, definition or function): the
// equations read t, pi, the built-in functions and the keywords as themselves, so a name of
// theirs would change what they mean. Empty if it can.
std::string WhyReserved(const std::string& name);

// --- networks (docs/networks.md) ---

// A model inside a network: its parts, read from its own file with the network's settings
// applied, under a name that prefixes its states, parameters, choices, surfaces and walls
// ("hip" makes "hip.U1").
struct InstanceParts {
  std::string name;
  std::string model;  // the model's own name
  ModelParts parts;
};

// A coupling term, added to the equation of one instance's state.
struct CouplingParts {
  std::string name;
  std::string doc;
  std::string target;       // "knee.U1"
  SourceText target_place;  // where target is given
  SourceText term;          // an expression reading the states of two instances
};

struct NetworkParts {
  ModelSpec spec;  // name, title, time unit, t_end, plot panels, the network's own parameters
  std::vector<InstanceParts> instances;
  SourceText definitions;  // the network's own definitions and functions (may be empty)
  std::vector<CouplingParts> couplings;
  int phase_instance = 0;  // whose phase reference is the network's
};

// A coupling term as a program of the composite's state and parameters: G, multiplied by the
// network's coupling_scale.
struct CouplingLayout {
  CouplingTermInfo info;
  Tape term;
};

struct CompiledNetwork {
  CompiledModel composite;
  std::vector<NetworkInstance> instances;
  std::vector<CouplingLayout> couplings;
  std::vector<CompiledModel> alone;  // each instance as a model of its own
};

// Throws InputError "file:line:column: message" for anything wrong in the parts.
CompiledNetwork BuildNetwork(NetworkParts parts);

}  // namespace nsprc::model_file
