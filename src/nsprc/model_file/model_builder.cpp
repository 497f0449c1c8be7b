#include "nsprc/model_file/model_builder.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <tuple>
#include <unordered_map>

#include <Eigen/Core>  // before the AutoDiff module, which does not include it itself
#include <unsupported/Eigen/AutoDiff>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model_file/equation_parser.h"
#include "nsprc/model_file/graph_text.h"

namespace nsprc::model_file {
namespace {

// Definitions referring to definitions (and functions to functions), with the expressions they
// are written in, nest at most this deep: a level of it takes up to 7 KB of stack under
// AddressSanitizer (1.3 KB in a release build), so this keeps within 4 MB of a thread's 8. Each
// reference counts a level and each operation or call it sits in another.
constexpr int kMaxResolveDepth = 500;
// A file expands to at most this many expression nodes (a step per node of the syntax read, a
// function's body once per distinct call): functions that call others twice, nested, would take
// exponential time. The models in models/ take under a thousand (a network of 256 hip joints
// some 60000); a million takes half a second and 80 MB.
constexpr long kMaxExpandedNodes = 1'000'000;
// A surface inside at most this many other conditions (each doubles its copies).
constexpr int kMaxNestedConditions = 10;
const std::string kOperandOf = "the operand of ";
// A copy of a surface split by an outer one is named "NAME (where OUTER is above)", OUTER cut to
// this length.
constexpr size_t kLongestOuterName = 40;
// Far more switching surfaces than a model has; finding and naming each new one compares it with
// all before it, so that the count bounds the time a file can take.
constexpr size_t kMaxSurfaces = 10000;

enum class Builtin { kSmooth, kValueless, kMin, kMax, kAbs, kClip, kHeav, kSign, kAtan2, kPow };

struct BuiltinFunction {
  const char* name;
  int arity;
  Op op;            // for the smooth functions
  Builtin special;  // kValueless: a plain Op
};

constexpr BuiltinFunction kBuiltins[] = {
    {"exp", 1, Op::kExp, Builtin::kValueless},     {"log", 1, Op::kLog, Builtin::kValueless},
    {"ln", 1, Op::kLog, Builtin::kValueless},      {"log10", 1, Op::kLog10, Builtin::kValueless},
    {"sqrt", 1, Op::kSqrt, Builtin::kValueless},   {"sin", 1, Op::kSin, Builtin::kValueless},
    {"cos", 1, Op::kCos, Builtin::kValueless},     {"tan", 1, Op::kTan, Builtin::kValueless},
    {"asin", 1, Op::kAsin, Builtin::kValueless},   {"acos", 1, Op::kAcos, Builtin::kValueless},
    {"atan", 1, Op::kAtan, Builtin::kValueless},   {"sinh", 1, Op::kSinh, Builtin::kValueless},
    {"cosh", 1, Op::kCosh, Builtin::kValueless},   {"tanh", 1, Op::kTanh, Builtin::kValueless},
    {"atan2", 2, Op::kAtan2, Builtin::kAtan2},     {"pow", 2, Op::kPow, Builtin::kPow},
    {"min", 2, Op::kConst, Builtin::kMin},         {"max", 2, Op::kConst, Builtin::kMax},
    {"abs", 1, Op::kConst, Builtin::kAbs},         {"clip", 3, Op::kConst, Builtin::kClip},
    {"heav", 1, Op::kConst, Builtin::kHeav},       {"sign", 1, Op::kConst, Builtin::kSign},
    {"smooth", 1, Op::kConst, Builtin::kSmooth},   {"noevent", 1, Op::kConst, Builtin::kSmooth},
};

const BuiltinFunction* FindBuiltin(const std::string& name) {
  for (const auto& b : kBuiltins) {
    if (name == b.name) return &b;
  }
  return nullptr;
}

// The words of the equation language (equation_parser.cpp), which no name can be.
constexpr const char* kKeywords[] = {"if", "then", "else", "and", "or", "not"};

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      // std::tolower takes an unsigned char's value: the bytes of UTF-8 text are negative chars.
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string Suggest(const std::string& name, const std::vector<std::string>& known) {
  // An edit distance costs the product of the lengths: a long name gets no suggestion, and a
  // known name whose length alone puts it too far is skipped. (Three suggestions of names that
  // long keep a message under 400 characters.)
  constexpr size_t kLongestMisspelt = 40;
  if (name.size() > kLongestMisspelt) return "";
  std::vector<std::pair<int, std::string>> close;
  const int limit = std::max(1, static_cast<int>(name.size()) / 3);
  for (const std::string& k : known) {
    if (k.size() > name.size() + limit || name.size() > k.size() + limit) continue;
    const int d = EditDistance(name, k);
    if (d <= limit) close.emplace_back(d, k);
  }
  if (close.empty()) return "";
  std::sort(close.begin(), close.end());
  std::string out = " (did you mean ";
  for (size_t i = 0; i < close.size() && i < 3; ++i) {
    if (i > 0) out += i + 1 == std::min<size_t>(close.size(), 3) ? " or " : ", ";
    out += QuoteInput(close[i].second);
  }
  return out + "?)";
}

// The source text of a syntax node, on one line, cut for a name or a message.
std::string TextOf(const SourceText& source, const Syntax& s) {
  std::string out;
  for (size_t i = s.begin; i < s.end && i < source.text.size(); ++i) {
    const char c = source.text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += c;
    }
  }
  if (out.size() > 60) out = out.substr(0, 57) + "...";
  return out;
}

// The cycle that `name` closes among the definitions being resolved (outermost first), as
// "a -> b -> a": only the definitions on the cycle, long names cut and the middle of a long cycle
// left out, so that the message stays short however the file is written.
std::string CycleText(const std::vector<std::string>& resolving, const std::string& name) {
  std::vector<std::string> cycle(std::find(resolving.begin(), resolving.end(), name),
                                 resolving.end());
  cycle.push_back(name);
  constexpr size_t kEnds = 4;  // names shown at each end of a long cycle
  constexpr size_t kLongestName = 20;
  std::string text;
  for (size_t i = 0; i < cycle.size(); ++i) {
    if (i > 0) text += " -> ";
    if (cycle.size() > 2 * kEnds + 1 && i == kEnds) {
      text += "(" + std::to_string(cycle.size() - 2 * kEnds) + " more)";
      i = cycle.size() - kEnds - 1;
      continue;
    }
    const std::string& n = cycle[i];
    text += n.size() > kLongestName ? n.substr(0, kLongestName - 3) + "..." : n;
  }
  return text;
}

// Where a surface comes from: its name (given or from the text) and its place.
struct Origin {
  std::string name;
  std::string where;
};

struct Unit;

struct Definition {
  const Statement* statement = nullptr;  // not a choice's
  const SourceText* source = nullptr;
  int choice = -1;  // the unit's own index
  std::vector<const Statement*> alternatives;  // per value of the choice
  std::vector<const SourceText*> sources;
  int node = -1;
  bool resolving = false;
};

// One model's equations inside the model being built, read in its own scope: a model file is
// one unit; a network has one per instance (prefix "hip.") and its own (prefix "", where
// "hip.theta" reads the instance's names).
struct Unit {
  ModelParts* parts = nullptr;
  std::string prefix;
  int first_state = 0, first_parameter = 0, first_choice = 0, first_wall = 0;
  std::vector<Statement> statements;
  std::vector<std::vector<std::vector<Statement>>> choice_statements;
  std::map<std::string, const Statement*> equation_of;
  std::map<std::string, const Statement*> functions;
  std::map<std::string, Definition> definitions;
  std::map<std::string, Unit*> instances;  // the network's own unit: by instance name
  PhaseReference phase;                    // resolved, in the composite's surfaces and walls

  const ModelSpec& spec() const { return parts->spec; }
};

class Builder {
 public:
  // One unit per entry; `units` must outlive the builder and not move.
  explicit Builder(std::vector<Unit>& units) : units_(units) {
    for (Unit& u : units_) {
      u.first_state = static_cast<int>(spec_.states.size());
      u.first_parameter = static_cast<int>(spec_.parameters.size());
      u.first_choice = static_cast<int>(spec_.choices.size());
      u.first_wall = static_cast<int>(spec_.walls.size());
      for (StateInfo s : u.spec().states) {
        s.name = u.prefix + s.name;
        spec_.states.push_back(std::move(s));
      }
      for (ParameterInfo p : u.spec().parameters) {
        p.name = u.prefix + p.name;
        spec_.parameters.push_back(std::move(p));
      }
      for (ChoiceInfo c : u.spec().choices) {
        c.name = u.prefix + c.name;
        spec_.choices.push_back(std::move(c));
      }
      for (WallInfo w : u.spec().walls) {
        w.name = u.prefix + w.name;
        spec_.walls.push_back(std::move(w));
      }
    }
  }

  // A model file: one unit, whose spec the model's is.
  CompiledModel BuildOne() {
    Unit& u = units_[0];
    spec_.name = u.spec().name;
    spec_.title = u.spec().title;
    spec_.time_unit = u.spec().time_unit;
    spec_.default_t_end = u.spec().default_t_end;
    spec_.plot_panels = u.spec().plot_panels;
    std::vector<int> field = CollectAndResolve();
    spec_.phase_reference = u.phase;
    return Finish(field);
  }

  // The units' equations: the field of every state, each unit's walls, initial state and phase.
  std::vector<int> CollectAndResolve() {
    for (Unit& u : units_) Collect(u);
    std::vector<int> field(spec_.states.size(), -1);
    for (Unit& u : units_) {
      UnitGuard in(*this, u);
      for (const Statement& s : u.statements) {
        if (s.kind != Statement::Kind::kEquation) continue;
        const int i = u.spec().StateIndex(s.name);
        field[u.first_state + i] = Resolve(s.body, u.parts->equations, nullptr, false, "");
      }
      for (size_t j = 0; j < u.parts->wall_c.size(); ++j) {
        walls_.push_back(WallNode(j));
        wall_sources_.push_back(&u.parts->wall_c[j]);
      }
      for (const ResetParts& r : u.parts->resets) AddReset(r);
      for (size_t i = 0; i < u.parts->init.size(); ++i) init_.push_back(InitNode(i));
      if (u.parts->phase_place.file.empty() && u.parts->phase_surface.text.empty() &&
          u.parts->phase_liftoff.empty() && u.parts->phase_reset.empty() &&
          u.parts->phase_sliding_exit.empty()) {
        continue;  // no phase reference: the network's own unit
      }
      u.phase = ResolvePhase();
    }
    return field;
  }

  // A term of the network's own unit (or of any unit), as a node.
  int ResolveTerm(Unit& u, const SourceText& source) {
    UnitGuard in(*this, u);
    const Syntax syntax = ParseExpression(source);
    return Resolve(syntax, source, nullptr, false, "");
  }

  // The compiled model of `field`, after the unused definitions are checked and the surfaces'
  // docs applied.
  CompiledModel Finish(const std::vector<int>& field) {
    CompiledModel out;
    CheckUnusedDefinitions(out.notes);
    for (Unit& u : units_) {
      UnitGuard in(*this, u);
      ApplySurfaceDocs();
    }
    // A jump surface with a constant normal may be slid along (Filippov sliding).
    for (size_t k = 0; k < surfaces_.size(); ++k) {
      int bad = -1;
      if (spec_.surfaces[k].kind == SurfaceKind::kJump && graph_.IsAffine(surfaces_[k], &bad)) {
        spec_.surfaces[k].filippov = true;
      }
    }
    CheckWallsDiffer();
    const PhaseReference& phase = spec_.phase_reference;
    if (phase.sliding_exit && !spec_.surfaces[phase.surface].filippov) {
      FailAt(units_[0].parts->phase_place, 0,
             "phase sliding_exit: surface " + QuoteInput(spec_.surfaces[phase.surface].name) +
                 " cannot be slid along (it must be a jump surface, affine in the states)");
    }
    out.field = Tape::Of(graph_, field);
    for (int f : field) out.field_rows.push_back(Tape::Of(graph_, {f}));
    for (int g : surfaces_) out.surfaces.push_back(Tape::Of(graph_, {g}));
    out.all_surfaces = Tape::Of(graph_, surfaces_);
    for (int c : walls_) out.walls.push_back(Tape::Of(graph_, {c}));
    out.resets.resize(surfaces_.size());
    out.reset_maps.resize(surfaces_.size());
    for (const auto& [k, map] : reset_maps_) {
      out.resets[k] = Tape::Of(graph_, map.nodes);
      out.reset_maps[k] = map.text;
    }
    out.init = Tape::Of(graph_, init_);
    for (int g : surfaces_) out.surface_functions.push_back(GraphText(graph_, g, spec_));
    out.surface_origins = origins_;
    out.init_origins = init_origins_;
    out.spec = spec_;
    return out;
  }

  Graph& graph() { return graph_; }
  // The function g of surface k.
  int SurfaceNode(int k) const { return surfaces_[k]; }
  ModelSpec& spec() { return spec_; }

 private:
  // Names are read in one unit at a time.
  struct UnitGuard {
    UnitGuard(Builder& b, Unit& u) : builder(b), outer(b.unit_) { builder.unit_ = &u; }
    ~UnitGuard() { builder.unit_ = outer; }
    Builder& builder;
    Unit* outer;
  };
  Unit& unit() { return *unit_; }
  const Unit& unit() const { return *unit_; }

  // --- the statements and the names they define ---

  void Collect(Unit& u) {
    u.statements = ParseEquations(u.parts->equations);
    std::set<std::string> reserved;
    for (const auto& s : u.spec().states) reserved.insert(s.name);
    for (const auto& p : u.spec().parameters) reserved.insert(p.name);
    for (const auto& [name, instance] : u.instances) reserved.insert(name);
    for (const Statement& s : u.statements) {
      const auto fail = [&](const std::string& message) {
        FailAt(u.parts->equations, s.begin, message);
      };
      if (s.kind == Statement::Kind::kEquation) {
        const int i = u.spec().StateIndex(s.name);
        if (i < 0) {
          if (!u.instances.empty()) {
            fail("a network's definitions cannot have equations: a coupling term adds to an "
                 "instance's equation ([[coupling]] target = \"INSTANCE.STATE\")");
          }
          fail(QuoteInput(s.name) + " is not a state" + Suggest(s.name, StateNames(u)));
        }
        if (!u.equation_of.emplace(s.name, &s).second) {
          fail("state " + QuoteInput(s.name) + " has a second equation");
        }
        continue;
      }
      CheckNewName(s.name, reserved, u.parts->equations, s.begin);
      reserved.insert(s.name);
      if (s.kind == Statement::Kind::kFunction) {
        u.functions.emplace(s.name, &s);
      } else {
        u.definitions.emplace(s.name, Definition{&s, &u.parts->equations});
      }
    }
    for (const auto& state : u.spec().states) {
      if (u.equation_of.count(state.name) == 0) {
        FailAt(u.parts->equations, u.parts->equations.text.size(),
               "state " + QuoteInput(state.name) + " has no equation (write " + state.name +
                   "' = ...)");
      }
    }
    CollectChoices(u, reserved);
  }

  // Each value of a choice defines the same names; a name then stands for the choice between
  // them.
  void CollectChoices(Unit& u, std::set<std::string>& reserved) {
    ModelParts& parts = *u.parts;
    u.choice_statements.resize(parts.choice_equations.size());
    for (size_t c = 0; c < parts.choice_equations.size(); ++c) {
      const ChoiceInfo& choice = parts.spec.choices[c];
      std::vector<std::string> first_names;
      u.choice_statements[c].reserve(parts.choice_equations[c].size());  // pointers stay valid
      for (size_t v = 0; v < parts.choice_equations[c].size(); ++v) {
        const SourceText& source = parts.choice_equations[c][v];
        u.choice_statements[c].push_back(ParseEquations(source));
        std::vector<std::string> names;
        for (const Statement& s : u.choice_statements[c][v]) {
          if (s.kind != Statement::Kind::kDefinition) {
            FailAt(source, s.begin, "a choice's equations are definitions (NAME = ...) only");
          }
          names.push_back(s.name);
          if (v == 0) {
            CheckNewName(s.name, reserved, source, s.begin);
            reserved.insert(s.name);
            Definition d;
            d.choice = static_cast<int>(c);
            d.alternatives.resize(choice.values.size());
            d.sources.resize(choice.values.size());
            u.definitions.emplace(s.name, d);
          }
          auto it = u.definitions.find(s.name);
          if (it == u.definitions.end() || it->second.choice != static_cast<int>(c)) {
            FailAt(source, s.begin,
                   QuoteInput(s.name) + " is not defined by the choice's first value " +
                       QuoteInput(choice.values[0]));
          }
          if (it->second.alternatives[v] != nullptr) {
            FailAt(source, s.begin, QuoteInput(s.name) + " is defined twice");
          }
          it->second.alternatives[v] = &s;
          it->second.sources[v] = &source;
        }
        if (v == 0) first_names = names;
        for (const std::string& name : first_names) {
          if (std::find(names.begin(), names.end(), name) == names.end()) {
            FailAt(source, 0, "choice " + QuoteInput(choice.name) + " value " +
                                  QuoteInput(choice.values[v]) + " does not define " +
                                  QuoteInput(name));
          }
        }
      }
    }
  }

  void CheckNewName(const std::string& name, const std::set<std::string>& reserved,
                    const SourceText& source, size_t at) {
    if (const std::string why = WhyReserved(name); !why.empty()) FailAt(source, at, why);
    if (name.find('.') != std::string::npos) {
      FailAt(source, at, QuoteInput(name) + ": a name with a dot reads an instance of a network "
                                            "(INSTANCE.NAME) and cannot be defined");
    }
    if (reserved.count(name) != 0) {
      FailAt(source, at, QuoteInput(name) + " is already defined (a state, parameter, "
                                            "definition or function)");
    }
  }

  static std::vector<std::string> StateNames(const Unit& u) {
    std::vector<std::string> names;
    for (const auto& s : u.spec().states) names.push_back(s.name);
    return names;
  }

  // The functions `u` knows, each with `prefix`, and without one the built-in functions too.
  static std::vector<std::string> KnownFunctions(const Unit& u, const std::string& prefix = "") {
    std::vector<std::string> names;
    for (const auto& [name, f] : u.functions) names.push_back(prefix + name);
    if (prefix.empty()) {
      for (const auto& b : kBuiltins) names.push_back(b.name);
    }
    return names;
  }

  // The names `u` knows, each with `prefix` (the instance's, when read from the network).
  static std::vector<std::string> KnownNames(const Unit& u, const std::string& prefix = "") {
    std::vector<std::string> names = StateNames(u);
    for (const auto& p : u.spec().parameters) names.push_back(p.name);
    for (const auto& [name, d] : u.definitions) names.push_back(name);
    for (const auto& [name, f] : u.functions) names.push_back(name);
    for (std::string& name : names) name = prefix + name;
    if (prefix.empty()) {
      for (const auto& [name, instance] : u.instances) {
        for (const auto& s : instance->spec().states) names.push_back(name + "." + s.name);
        for (const auto& p : instance->spec().parameters) names.push_back(name + "." + p.name);
      }
      for (const auto& b : kBuiltins) names.push_back(b.name);
      names.push_back("pi");
    }
    return names;
  }

  // --- expressions ---

  struct Scope {
    const std::vector<std::string>* names;
    std::vector<int> nodes;
  };

  struct DepthGuard {
    DepthGuard(Builder& b, const SourceText& source, size_t at) : builder(b) {
      if (++builder.depth_ > kMaxResolveDepth) {
        FailAt(source, at, "definitions and functions nest too deeply here (more than " +
                               std::to_string(kMaxResolveDepth) +
                               " levels, each reference and each operation around it one)");
      }
      if (++builder.expanded_ > kMaxExpandedNodes) builder.FailExpansion(source, at);
    }
    ~DepthGuard() { --builder.depth_; }
    Builder& builder;
  };

  // The node of `s`. Inside smooth(...) every branch is taken by value; elsewhere a branch on the
  // state is a switching surface. `hint` names the surface `s` itself creates (a definition's
  // name).
  int Resolve(const Syntax& s, const SourceText& source, const Scope* scope, bool smooth,
              const std::string& hint) {
    DepthGuard guard(*this, source, s.begin);
    switch (s.kind) {
      case Syntax::Kind::kNumber: return graph_.Const(s.number);
      case Syntax::Kind::kName: return ResolveName(s, source, scope);
      case Syntax::Kind::kCall: return ResolveCall(s, source, scope, smooth, hint);
      case Syntax::Kind::kUnary: {
        const int a = Resolve(s.args[0], source, scope, smooth, "");
        if (s.name == "-") return graph_.Negate(a);
        return Logical(graph_.Binary(Op::kSub, graph_.Const(1),
                                     Truth(a, s.args[0], source, smooth, kOperandOf + "'not'")));
      }
      case Syntax::Kind::kIf: {
        const int condition =
            Truth(Resolve(s.args[0], source, scope, smooth, ""), s.args[0], source, smooth,
                  "the condition of 'if'");
        const int then = Resolve(s.args[1], source, scope, smooth, "");
        const int otherwise = Resolve(s.args[2], source, scope, smooth, "");
        return graph_.IfValue(graph_.Binary(Op::kSub, condition, graph_.Const(0.5)), then,
                              otherwise);
      }
      case Syntax::Kind::kBinary: break;
    }
    return ResolveBinary(s, source, scope, smooth, hint);
  }

  // A chain of binary operators, resolved along its left spine in a loop: a long sum is a
  // left-deep tree, and recursing into it would go as deep as it has terms.
  int ResolveBinary(const Syntax& s, const SourceText& source, const Scope* scope, bool smooth,
                    const std::string& hint) {
    std::vector<const Syntax*> spine{&s};
    while (spine.back()->args[0].kind == Syntax::Kind::kBinary) {
      spine.push_back(&spine.back()->args[0]);
    }
    int value = Resolve(spine.back()->args[0], source, scope, smooth, "");
    const std::string none;
    for (size_t i = spine.size(); i-- > 0;) {
      const int b = Resolve(spine[i]->args[1], source, scope, smooth, "");
      value = Combine(*spine[i], value, b, source, smooth, i == 0 ? hint : none);
    }
    return value;
  }

  // `a op b` for the binary node `s`; `hint` names the surface a comparison creates.
  int Combine(const Syntax& s, int a, int b, const SourceText& source, bool smooth,
              const std::string& hint) {
    const std::string& op = s.name;
    if (op == "+") return graph_.Binary(Op::kAdd, a, b);
    if (op == "-") return graph_.Binary(Op::kSub, a, b);
    if (op == "*") return graph_.Binary(Op::kMul, a, b);
    if (op == "/") return graph_.Binary(Op::kDiv, a, b);
    if (op == "^") return graph_.Binary(Op::kPow, a, b);
    if (op == "and" || op == "or") {
      const std::string what = kOperandOf + QuoteInput(op);
      a = Truth(a, s.args[0], source, smooth, what);
      b = Truth(b, s.args[1], source, smooth, what);
      const int both = graph_.Binary(Op::kMul, a, b);
      return Logical(op == "and" ? both
                                 : graph_.Binary(Op::kSub, graph_.Binary(Op::kAdd, a, b), both));
    }
    // A comparison: true (1) on one side of the surface a - b = 0.
    const int g = graph_.Binary(Op::kSub, a, b);
    const bool greater = op == ">" || op == ">=";
    const Origin origin = OriginOf(source, s.begin, hint,
                                   TextOf(source, s.args[0]) + " = " + TextOf(source, s.args[1]),
                                   a, b);
    return Branch(g, SurfaceKind::kJump, graph_.Const(greater ? 1 : 0),
                  graph_.Const(greater ? 0 : 1), smooth, origin, source, s.begin);
  }

  int ResolveName(const Syntax& s, const SourceText& source, const Scope* scope) {
    if (scope != nullptr) {
      for (size_t i = 0; i < scope->names->size(); ++i) {
        if ((*scope->names)[i] == s.name) return scope->nodes[i];
      }
    }
    if (Unit* instance = InstanceOf(s, source, /*function=*/false)) {
      Syntax local = s;
      local.name = s.name.substr(s.name.find('.') + 1);
      UnitGuard in(*this, *instance);
      return ResolveName(local, source, nullptr);
    }
    const ModelSpec& spec = unit().spec();
    if (const int i = spec.StateIndex(s.name); i >= 0) return graph_.State(unit().first_state + i);
    if (const int i = spec.ParameterIndex(s.name); i >= 0) {
      return graph_.Param(unit().first_parameter + i);
    }
    if (s.name == "pi") return graph_.Const(std::numbers::pi);
    if (s.name == "t") {
      FailAt(source, s.begin, "time 't' cannot appear in a model: models are autonomous (make "
                              "time a state with t' = 1 if you need it)");
    }
    if (auto it = unit().definitions.find(s.name); it != unit().definitions.end()) {
      return DefinitionNode(s.name, it->second, source, s.begin);
    }
    if (unit().functions.count(s.name) != 0 || FindBuiltin(s.name) != nullptr) {
      FailAt(source, s.begin, QuoteInput(s.name) + " is a function: call it with arguments");
    }
    FailAt(source, s.begin,
           "unknown name " + QuoteInput(s.name) + Suggest(s.name, KnownNames(unit())));
  }

  // For "hip.theta" read in a network's own unit, the instance "hip", once it is known to have
  // "theta" (a state, parameter or definition; with `function`, a function); else nullptr.
  Unit* InstanceOf(const Syntax& s, const SourceText& source, bool function) {
    const size_t dot = s.name.find('.');
    if (dot == std::string::npos || unit().instances.empty()) return nullptr;
    const std::string instance = s.name.substr(0, dot);
    const std::string name = s.name.substr(dot + 1);
    const auto it = unit().instances.find(instance);
    if (it == unit().instances.end()) {
      std::vector<std::string> names;
      for (const auto& [known, u] : unit().instances) names.push_back(known);
      FailAt(source, s.begin, "unknown instance " + QuoteInput(instance) + " in " +
                                  QuoteInput(s.name) + Suggest(instance, names));
    }
    const Unit& u = *it->second;
    const bool known = function ? u.functions.count(name) != 0
                                : u.spec().StateIndex(name) >= 0 ||
                                      u.spec().ParameterIndex(name) >= 0 ||
                                      u.definitions.count(name) != 0;
    if (!known) {
      FailAt(source, s.begin, std::string(function ? "unknown function " : "unknown name ") +
                                  QuoteInput(s.name) +
                                  Suggest(s.name, function ? KnownFunctions(u, instance + ".")
                                                           : KnownNames(u, instance + ".")));
    }
    return it->second;
  }

  int DefinitionNode(const std::string& name, Definition& d, const SourceText& source,
                     size_t at) {
    if (d.node >= 0) return d.node;
    if (d.resolving) {
      FailAt(source, at,
             "definitions refer to each other in a cycle: " + CycleText(resolving_, name));
    }
    d.resolving = true;
    resolving_.push_back(name);
    if (d.choice < 0) {
      d.node = Resolve(d.statement->body, *d.source, nullptr, false, name);
    } else {
      d.node = ChoiceNode(name, d);
    }
    resolved_.push_back(&d);
    resolving_.pop_back();
    d.resolving = false;
    return d.node;
  }

  // A choice's definition. When every value creates the same number of new surfaces of the same
  // kinds (sign(theta) for one, sign(omega) for the other), those are one surface each whose
  // function depends on the choice, as a compiled model would declare them.
  int ChoiceNode(const std::string& name, const Definition& d) {
    std::vector<int> values;
    std::vector<size_t> first_new;
    const size_t resolved_before = resolved_.size();
    for (size_t v = 0; v < d.alternatives.size(); ++v) {
      first_new.push_back(surfaces_.size());
      values.push_back(Resolve(d.alternatives[v]->body, *d.sources[v], nullptr, false, name));
    }
    first_new.push_back(surfaces_.size());
    const size_t count = first_new[1] - first_new[0];
    bool same = count > 0;
    // A definition a value uses (z = w), resolved there for the first time, keeps reading the
    // surfaces it created: those must stay as they are, neither dropped nor merged.
    for (size_t r = resolved_before; same && r < resolved_.size(); ++r) {
      const std::vector<int> read = graph_.SidesRead(resolved_[r]->node);
      same = read.empty() || read.back() < static_cast<int>(first_new[0]);
    }
    for (size_t v = 1; same && v < values.size(); ++v) {
      same = first_new[v + 1] - first_new[v] == count;
      for (size_t i = 0; same && i < count; ++i) {
        same = spec_.surfaces[first_new[v] + i].kind == spec_.surfaces[first_new[0] + i].kind;
      }
    }
    const int choice = unit().first_choice + d.choice;
    if (!same) return graph_.Choice(choice, std::move(values));
    for (size_t i = 0; i < count; ++i) {
      const int merged = static_cast<int>(first_new[0] + i);
      std::vector<int> functions{surfaces_[merged]};
      for (size_t v = 1; v < values.size(); ++v) {
        const int other = static_cast<int>(first_new[v] + i);
        functions.push_back(surfaces_[other]);
        values[v] = graph_.RenameSurface(values[v], other, merged);
      }
      surfaces_[merged] = graph_.Choice(choice, std::move(functions));
    }
    surfaces_.resize(first_new[1]);
    origins_.resize(first_new[1]);
    spec_.surfaces.resize(first_new[1]);
    ForgetInlinedCalls();
    return graph_.Choice(choice, std::move(values));
  }

  int ResolveCall(const Syntax& s, const SourceText& source, const Scope* scope, bool smooth,
                  const std::string& hint) {
    const int given = static_cast<int>(s.args.size());
    if (Unit* instance = InstanceOf(s, source, /*function=*/true)) {
      std::vector<int> args;
      for (const Syntax& arg : s.args) args.push_back(Resolve(arg, source, scope, smooth, ""));
      UnitGuard in(*this, *instance);
      const std::string name = s.name.substr(s.name.find('.') + 1);
      return Inline(*unit().functions.at(name), s, std::move(args), source, smooth, hint);
    }
    if (auto it = unit().functions.find(s.name); it != unit().functions.end()) {
      std::vector<int> args;
      for (const Syntax& arg : s.args) args.push_back(Resolve(arg, source, scope, smooth, ""));
      return Inline(*it->second, s, std::move(args), source, smooth, hint);
    }
    const BuiltinFunction* b = FindBuiltin(s.name);
    if (b == nullptr) {
      if (unit().spec().StateIndex(s.name) >= 0 || unit().spec().ParameterIndex(s.name) >= 0 ||
          unit().definitions.count(s.name) != 0) {
        FailAt(source, s.begin, QuoteInput(s.name) + " is not a function (write * to multiply)");
      }
      FailAt(source, s.begin,
             "unknown function " + QuoteInput(s.name) + Suggest(s.name, KnownFunctions(unit())));
    }
    if (given != b->arity) {
      FailAt(source, s.begin, QuoteInput(s.name) + " takes " + std::to_string(b->arity) +
                                  (b->arity == 1 ? " argument" : " arguments") + ", got " +
                                  std::to_string(given));
    }
    const bool inner_smooth = smooth || b->special == Builtin::kSmooth;
    std::vector<int> a;
    for (const Syntax& arg : s.args) a.push_back(Resolve(arg, source, scope, inner_smooth, ""));
    auto text = [&](int i) { return TextOf(source, s.args[i]); };
    auto origin = [&](std::string name, int left = -1, int right = -1) {
      return OriginOf(source, s.begin, hint, std::move(name), left < 0 ? a[0] : left, right);
    };
    const auto kink = SurfaceKind::kKink;
    const auto jump = SurfaceKind::kJump;
    switch (b->special) {
      case Builtin::kValueless: return graph_.Unary(b->op, a[0]);
      case Builtin::kAtan2: return graph_.Binary(Op::kAtan2, a[0], a[1]);
      case Builtin::kPow: return graph_.Binary(Op::kPow, a[0], a[1]);
      case Builtin::kSmooth: return a[0];
      case Builtin::kMin:
        return Branch(graph_.Binary(Op::kSub, a[0], a[1]), kink, a[1], a[0], smooth,
                      origin(text(0) + " = " + text(1), a[0], a[1]), source, s.begin);
      case Builtin::kMax:
        return Branch(graph_.Binary(Op::kSub, a[0], a[1]), kink, a[0], a[1], smooth,
                      origin(text(0) + " = " + text(1), a[0], a[1]), source, s.begin);
      case Builtin::kAbs:
        if (smooth) return graph_.Unary(Op::kAbsValue, a[0]);
        return Branch(a[0], kink, a[0], graph_.Negate(a[0]), smooth, origin(text(0) + " = 0"),
                      source, s.begin);
      case Builtin::kClip: {
        const int top = Branch(graph_.Binary(Op::kSub, a[0], a[2]), kink, a[2], a[0], smooth,
                               origin(text(0) + " = " + text(2), a[0], a[2]), source, s.begin);
        return Branch(graph_.Binary(Op::kSub, a[0], a[1]), kink, top, a[1], smooth,
                      origin(text(0) + " = " + text(1), a[0], a[1]), source, s.begin);
      }
      case Builtin::kHeav:
        return Branch(a[0], jump, graph_.Const(1), graph_.Const(0), smooth,
                      origin(text(0) + " = 0"), source, s.begin);
      case Builtin::kSign:
        return Branch(a[0], jump, graph_.Const(1), graph_.Const(-1), smooth,
                      origin(text(0) + " = 0"), source, s.begin);
    }
    return a[0];
  }

  // The body of function `f` (of the current unit) called at `s` with `args`. A call with the
  // arguments of an earlier one is that call's node: resolving it again would find the same
  // nodes and surfaces, and f(a) = g(a) + g(-a) nested would take time exponential in the depth.
  int Inline(const Statement& f, const Syntax& s, std::vector<int> args, const SourceText& source,
             bool smooth, const std::string& hint) {
    if (args.size() != f.parameters.size()) {
      FailAt(source, s.begin, "function " + QuoteInput(s.name) + " takes " +
                                  std::to_string(f.parameters.size()) + " arguments, got " +
                                  std::to_string(args.size()));
    }
    const std::string key = unit().prefix + f.name;
    if (std::find(calling_.begin(), calling_.end(), key) != calling_.end()) {
      FailAt(source, s.begin, "function " + QuoteInput(s.name) + " calls itself");
    }
    InlineKey memo_key{key, args, smooth};
    if (auto it = inlined_.find(memo_key); it != inlined_.end()) return it->second;
    Scope inner{&f.parameters, std::move(args)};
    calling_.push_back(key);
    call_sites_.push_back(source.Where(s.begin));
    const int node = Resolve(f.body, unit().parts->equations, &inner, smooth, hint);
    call_sites_.pop_back();
    calling_.pop_back();
    inlined_.emplace(std::move(memo_key), node);
    return node;
  }

  // Refuses a file that expands to more than kMaxExpandedNodes, at the outermost call being
  // inlined (the expression that expands), or where the expansion is.
  [[noreturn]] void FailExpansion(const SourceText& source, size_t at) const {
    const std::string where = call_sites_.empty() ? source.Where(at) : call_sites_.front();
    throw InputError(where + ": the definitions and functions expand to more than " +
                     std::to_string(kMaxExpandedNodes) +
                     " expression nodes here (functions calling others several times, nested?)");
  }

  // Nodes found by calls inlined before read surfaces by index: once surfaces are merged or
  // dropped, they are resolved again.
  void ForgetInlinedCalls() { inlined_.clear(); }

  // A surface's name and place. Inside a function the body's text names the arguments, not what
  // they are at this call, so the surface is named by its function and placed at the outermost
  // call.
  Origin OriginOf(const SourceText& source, size_t at, const std::string& hint,
                  std::string text_name, int left, int right) const {
    Origin origin{unit().prefix + (hint.empty() ? std::move(text_name) : hint), source.Where(at)};
    if (call_sites_.empty()) return origin;
    origin.where = call_sites_.front();
    if (hint.empty()) {  // the composite's names: prefixed already
      origin.name = GraphText(graph_, left, spec_) + " = " +
                    (right < 0 ? std::string(1, '0') : GraphText(graph_, right, spec_));
    }
    return origin;
  }

  // `above` where g >= 0, else `below`. On the state, by a switching surface g = 0 and the
  // frozen side; a g that reads other surfaces' sides is split into one surface per branch, so
  // that each surface is a function of the state alone.
  // Whether `node` only takes the values 0 and 1: a comparison (each side of its surface), heav,
  // and what and, or, not make of such.
  bool IsTruth(int node) const {
    if (truths_.count(node) != 0) return true;
    const Node& n = graph_[node];
    if (n.op == Op::kConst) return n.value == 0.0 || n.value == 1.0;
    if (n.op == Op::kSide) return IsTruth(n.a) && IsTruth(n.b);
    if (n.op == Op::kIfValue) return IsTruth(n.b) && IsTruth(n.c);
    return false;
  }

  int Logical(int node) {
    truths_.insert(node);
    return node;
  }

  // `node` as the operand of a logical operator or the condition of 'if' (`what`). A comparison
  // is one; a value of the parameters alone is true where it is not 0, as C and XPPAUT read it
  // (arithmetic on it, not(x) = 1 - x, gave 0.5 for not(0.5)); a value of the state is refused:
  // it would need a surface where it is 0. In smooth(...) a value of the state stays arithmetic
  // (on smoothed steps, which lie between 0 and 1).
  int Truth(int node, const Syntax& s, const SourceText& source, bool smooth,
            const std::string& what) {
    if (IsTruth(node)) return node;
    const bool of_state = graph_[node].state_dependent || graph_[node].side_dependent;
    if (of_state && smooth) return node;
    if (of_state) {
      FailAt(source, s.begin,
             what + " must be a comparison (such as x > 0) or combine comparisons with and, or, "
                    "not");
    }
    const int magnitude = graph_.Unary(Op::kAbsValue, node);
    return Logical(graph_.IfValue(graph_.Negate(magnitude), graph_.Const(0), graph_.Const(1)));
  }

  int Branch(int g, SurfaceKind kind, int above, int below, bool smooth, const Origin& origin,
             const SourceText& source, size_t at, int nesting = 0) {
    if (smooth || !graph_[g].state_dependent) return graph_.IfValue(g, above, below);
    const std::vector<int> sides = graph_.SidesRead(g);
    if (sides.empty()) {
      const auto [k, sense] = SurfaceFor(g, kind, origin);
      return graph_.Side(k, sense, above, below);
    }
    if (nesting >= kMaxNestedConditions) {
      FailAt(source, at, "a condition nested in more than " +
                             std::to_string(kMaxNestedConditions) + " others");
    }
    const int k = sides[0];
    // The outer surface's name, cut: it may itself be a split one's, and names that each
    // contained their outer ones in full grew with every level (to megabytes of names).
    std::string outer = spec_.surfaces[k].name;
    if (outer.size() > kLongestOuterName) outer = outer.substr(0, kLongestOuterName - 3) + "...";
    Origin plus = origin, minus = origin;
    plus.name += " (where " + outer + " is above)";
    minus.name += " (where " + outer + " is below)";
    const int if_plus = Branch(graph_.Specialize(g, k, +1), kind, above, below, smooth, plus,
                               source, at, nesting + 1);
    const int if_minus = Branch(graph_.Specialize(g, k, -1), kind, above, below, smooth, minus,
                                source, at, nesting + 1);
    return graph_.Side(k, +1, if_plus, if_minus);
  }

  // The surface g = 0 (or -g = 0: then sense -1), created if new. A surface used both as a kink
  // and as a jump is a jump.
  std::pair<int, int> SurfaceFor(int g, SurfaceKind kind, const Origin& origin) {
    const int negated = graph_.Negate(g);
    for (size_t k = 0; k < surfaces_.size(); ++k) {
      if (surfaces_[k] != g && surfaces_[k] != negated) continue;
      SurfaceInfo& info = spec_.surfaces[k];
      if (kind == SurfaceKind::kJump) info.kind = kind;
      if (kind == SurfaceKind::kKink && info.kind == SurfaceKind::kMarker) info.kind = kind;
      return {static_cast<int>(k), surfaces_[k] == g ? +1 : -1};
    }
    if (surfaces_.size() >= kMaxSurfaces) {
      throw InputError(origin.where + ": more than " + std::to_string(kMaxSurfaces) +
                       " switching surfaces");
    }
    std::string name = origin.name;
    for (int copy = 2; HasSurfaceNamed(name); ++copy) name = origin.name + " #" + std::to_string(copy);
    spec_.surfaces.push_back({name, kind, ""});
    surfaces_.push_back(g);
    origins_.push_back(origin.where);
    return {static_cast<int>(surfaces_.size()) - 1, +1};
  }

  bool HasSurfaceNamed(const std::string& name) const {
    for (const auto& s : spec_.surfaces) {
      if (s.name == name) return true;
    }
    return false;
  }

  // --- walls, initial state, phase ---

  int WallNode(size_t j) {
    const SourceText& source = unit().parts->wall_c[j];
    const Syntax syntax = ParseExpression(source);
    const int c = Resolve(syntax, source, nullptr, false, "");
    const std::string wall = "wall " + QuoteInput(unit().spec().walls[j].name);
    if (!graph_[c].state_dependent) FailAt(source, 0, wall + ": c does not depend on the state");
    if (graph_[c].side_dependent) {
      FailAt(source, 0, wall + ": c must be affine in the states, without min, max, abs, if or "
                               "comparisons");
    }
    int bad = -1;
    if (!graph_.IsAffine(c, &bad)) {
      FailAt(source, 0, wall + ": c is not affine in the states: " +
                            QuoteInput(GraphText(graph_, bad, spec_)));
    }
    return c;
  }

  // An affine node n.x + b at the default parameters and choices, as [n..., b]: b its value at
  // x = 0 and n its exact derivatives there.
  std::vector<double> AffineForm(int c) const {
    using Scalar = Eigen::AutoDiffScalar<Eigen::VectorXd>;
    const int n = static_cast<int>(spec_.states.size());
    std::vector<Scalar> x, p;
    for (int i = 0; i < n; ++i) x.emplace_back(0.0, n, i);
    for (const ParameterInfo& info : spec_.parameters) p.emplace_back(info.value);
    DiscreteState d;
    for (const ChoiceInfo& choice : spec_.choices) d.choice.push_back(choice.value);
    Scalar value;
    Tape::Of(graph_, {c}).Run(d, x.data(), p.data(), &value);
    std::vector<double> form(n + 1, 0.0);
    for (int i = 0; i < n && i < value.derivatives().size(); ++i) form[i] = value.derivatives()[i];
    form[n] = value.value();
    return form;
  }

  // Two walls that are one constraint (c of one a multiple of the other's: parallel normals, one
  // zero set) would both hold the state at once, and the projection onto them is singular.
  void CheckWallsDiffer() const {
    std::vector<std::vector<double>> forms;
    for (int c : walls_) forms.push_back(AffineForm(c));
    for (size_t j = 0; j < forms.size(); ++j) {
      for (size_t i = 0; i < j; ++i) {
        const double ratio = Multiple(forms[i], forms[j]);
        if (ratio == 0.0) continue;
        const std::string walls = "walls " + QuoteInput(spec_.walls[i].name) + " and " +
                                  QuoteInput(spec_.walls[j].name);
        FailAt(*wall_sources_[j], 0,
               ratio > 0 ? walls + " are the same constraint (parallel normals, one zero set): "
                                   "keep one"
                         : walls + " face each other on one zero set: the state could only stay "
                                   "on it");
      }
    }
  }

  // r with b = r a (to rounding; its sign), or 0 if there is none or a's normal is zero.
  static double Multiple(const std::vector<double>& a, const std::vector<double>& b) {
    size_t m = 0;
    double scale = 0.0;
    for (size_t i = 0; i + 1 < a.size(); ++i) {
      if (std::abs(a[i]) > std::abs(a[m])) m = i;
      scale = std::max({scale, std::abs(a[i]), std::abs(b[i])});
    }
    if (a[m] == 0.0) return 0.0;
    const double r = b[m] / a[m];
    scale = std::max({scale, std::abs(a.back()), std::abs(b.back())});
    constexpr double kRounding = 1e-12;
    for (size_t i = 0; i < a.size(); ++i) {
      if (std::abs(b[i] - r * a[i]) > kRounding * scale * std::max(1.0, std::abs(r))) return 0.0;
    }
    return r;
  }

  // A smooth function of the state and parameters for a guard or a reset map: no min, max, abs,
  // if or comparisons (they would make the reset's derivatives jump).
  int SmoothNode(const Syntax& syntax, const SourceText& source, const std::string& what) {
    const int node = Resolve(syntax, source, nullptr, /*smooth=*/false, "");
    if (graph_[node].side_dependent) {
      FailAt(source, syntax.begin, what + " must be a smooth function of the state (no min, max, "
                                          "abs, if or comparisons inside)");
    }
    return node;
  }

  // A reset's guard, as a surface of its own (never merged: its crossings reset the state), and
  // its map over the whole state: the states it sets, every other one unchanged.
  void AddReset(const ResetParts& r) {
    const std::string reset = "reset " + QuoteInput(r.name);
    const int g = SmoothNode(ParseExpression(r.guard), r.guard, reset + ": the guard");
    if (!graph_[g].state_dependent) FailAt(r.guard, 0, reset + ": the guard does not depend on the state");
    if (surfaces_.size() >= kMaxSurfaces) {
      FailAt(r.guard, 0, "more than " + std::to_string(kMaxSurfaces) + " switching surfaces");
    }
    const std::string name = unit().prefix + r.name;
    if (HasSurfaceNamed(name)) FailAt(r.guard, 0, reset + ": a surface already has this name");
    for (const auto& [k, other] : reset_maps_) {
      if (surfaces_[k] == g || surfaces_[k] == graph_.Negate(g)) {
        FailAt(r.guard, 0, reset + " has the guard of reset " + QuoteInput(spec_.surfaces[k].name) +
                               ": make them one reset (set can assign several states)");
      }
    }
    SurfaceInfo info{name, SurfaceKind::kReset, r.doc};
    info.direction = r.direction;
    spec_.surfaces.push_back(std::move(info));
    surfaces_.push_back(g);
    origins_.push_back(r.guard.Where(0));

    ResetMap map;
    for (int i = 0; i < static_cast<int>(spec_.states.size()); ++i) map.nodes.push_back(graph_.State(i));
    std::set<std::string> set;
    for (const Statement& statement : ParseEquations(r.set)) {
      const auto fail = [&](const std::string& message) { FailAt(r.set, statement.begin, message); };
      if (statement.kind != Statement::Kind::kDefinition) {
        fail(reset + ": each line of set is STATE = EXPR, the state's value after the reset");
      }
      const int i = unit().spec().StateIndex(statement.name);
      if (i < 0) {
        std::vector<std::string> names;
        for (const auto& x : unit().spec().states) names.push_back(x.name);
        fail(reset + ": " + QuoteInput(statement.name) + " is not a state" +
             Suggest(statement.name, names));
      }
      if (!set.insert(statement.name).second) fail(reset + ": " + QuoteInput(statement.name) + " is set twice");
      map.nodes[unit().first_state + i] = SmoothNode(statement.body, r.set, reset + ": a new value");
      map.text += (map.text.empty() ? "" : ", ") + unit().prefix + statement.name + " = " +
                  TextOf(r.set, statement.body);
    }
    if (set.empty()) FailAt(r.set, 0, reset + ": set names no state");
    reset_maps_.emplace_back(static_cast<int>(surfaces_.size()) - 1, std::move(map));
  }

  int InitNode(size_t i) {
    const SourceText& source = unit().parts->init[i];
    init_origins_.push_back(source.text.empty() ? std::string() : source.Where(0));
    if (source.text.empty()) return graph_.Const(0.0);
    const Syntax syntax = ParseExpression(source);
    const int node = Resolve(syntax, source, nullptr, false, "");
    if (graph_[node].state_dependent || graph_[node].side_dependent) {
      FailAt(source, 0, "the initial value of " + QuoteInput(unit().spec().states[i].name) +
                            " depends on the state: give a number or an expression of "
                            "parameters");
    }
    // The initial state is computed from the parameters alone, without the choices.
    if (!Tape::Of(graph_, {node}).choice_registers.empty()) {
      FailAt(source, 0, "the initial value of " + QuoteInput(unit().spec().states[i].name) +
                            " depends on a choice: give a number or an expression of parameters");
    }
    return node;
  }

  // The current unit's phase reference, in the composite's surfaces and walls.
  // The surface the current unit names `name`, or -1; `names` gets those of kind `kind`, for a
  // suggestion.
  int SurfaceNamed(const std::string& name, SurfaceKind kind, std::vector<std::string>& names) {
    const std::string full = unit().prefix + name;
    for (size_t k = 0; k < spec_.surfaces.size(); ++k) {
      if (spec_.surfaces[k].name == full) return static_cast<int>(k);
      if (spec_.surfaces[k].kind == kind) names.push_back(spec_.surfaces[k].name);
    }
    return -1;
  }

  // For a node that is a comparison (one surface's side, a constant on each), that surface and
  // the sense of g toward the larger constant (true); else {-1, 0}.
  std::pair<int, int> SideSurface(int node) const {
    const Node& n = graph_[node];
    if (n.op != Op::kSide || !graph_.IsConst(n.a) || !graph_.IsConst(n.b)) return {-1, 0};
    const int toward = graph_.ConstValue(n.a) > graph_.ConstValue(n.b) ? +1 : -1;
    return {n.index, static_cast<int>(n.value) * toward};
  }

  // SideSurface of the current unit's definition `name`, once the equations resolved it.
  std::pair<int, int> ComparisonSurface(const std::string& name) const {
    const auto it = unit().definitions.find(name);
    if (it == unit().definitions.end() || it->second.node < 0) return {-1, 0};
    return SideSurface(it->second.node);
  }

  PhaseReference ResolvePhase() {
    const ModelParts& parts = *unit().parts;
    PhaseReference phase;
    if (!parts.phase_reset.empty()) {
      std::vector<std::string> names;
      const int k = SurfaceNamed(parts.phase_reset, SurfaceKind::kReset, names);
      if (k < 0 || spec_.surfaces[k].kind != SurfaceKind::kReset) {
        FailAt(parts.phase_place, 0, "phase reset " + QuoteInput(parts.phase_reset) +
                                         " is not a reset" + Suggest(parts.phase_reset, names));
      }
      phase.surface = k;
      phase.direction = spec_.surfaces[k].direction;
      return phase;
    }
    if (!parts.phase_sliding_exit.empty()) {
      // The surface is found in the equations; whether it can be slid along is known in Finish.
      std::vector<std::string> names;
      phase.surface = SurfaceNamed(parts.phase_sliding_exit, SurfaceKind::kJump, names);
      int sense = +1;
      // A comparison's definition is its surface, "rising" toward true however it is written
      // (faster = y > v0 or v0 < y), as for a phase surface.
      if (const auto [k, toward] = ComparisonSurface(parts.phase_sliding_exit); k >= 0) {
        phase.surface = k;
        sense = toward;
      }
      if (phase.surface < 0) {
        FailAt(parts.phase_place, 0, "phase sliding_exit " + QuoteInput(parts.phase_sliding_exit) +
                                         " is not a surface of the equations" +
                                         Suggest(parts.phase_sliding_exit, names) +
                                         " (a surface takes the name of the definition it is, as "
                                         "in stuck = y > v0)");
      }
      phase.direction = sense * parts.phase_direction;
      phase.sliding_exit = true;
      return phase;
    }
    if (!parts.phase_liftoff.empty()) {
      for (size_t j = 0; j < parts.spec.walls.size(); ++j) {
        if (parts.spec.walls[j].name == parts.phase_liftoff) {
          phase.liftoff_wall = unit().first_wall + static_cast<int>(j);
        }
      }
      if (phase.liftoff_wall < 0) {
        std::vector<std::string> names;
        for (const auto& w : parts.spec.walls) names.push_back(w.name);
        FailAt(parts.phase_place, 0, "phase liftoff " + QuoteInput(parts.phase_liftoff) +
                                         " is not a wall" + Suggest(parts.phase_liftoff, names));
      }
      return phase;
    }
    const SourceText& source = parts.phase_surface;
    const Syntax syntax = ParseExpression(source);
    const int g = Resolve(syntax, source, nullptr, false, "");
    const Node& n = graph_[g];
    // A comparison's definition: phase zero where its surface is crossed toward true.
    if (const auto [k, toward] = SideSurface(g); k >= 0) {
      phase.surface = k;
      phase.direction = toward * parts.phase_direction;
      return phase;
    }
    if (!n.state_dependent) FailAt(source, 0, "the phase surface does not depend on the state");
    if (n.side_dependent) {
      FailAt(source, 0, "the phase surface must be a smooth function of the state (no min, max, "
                        "abs, if or comparisons inside)");
    }
    const auto [k, sense] = SurfaceFor(
        g, SurfaceKind::kMarker, {unit().prefix + TextOf(source, syntax) + " = 0", source.Where(0)});
    phase.surface = k;
    phase.direction = sense * parts.phase_direction;
    return phase;
  }

  // Definitions no output uses are still checked (names, cycles); surfaces found only in them
  // are dropped.
  void CheckUnusedDefinitions(std::vector<std::string>& notes) {
    const size_t surfaces = surfaces_.size();
    for (Unit& u : units_) {
      UnitGuard in(*this, u);
      for (auto& [name, d] : u.definitions) {
        if (d.node >= 0) continue;
        const SourceText& source = d.choice < 0 ? *d.source : *d.sources[0];
        const size_t at = d.choice < 0 ? d.statement->begin : d.alternatives[0]->begin;
        DefinitionNode(name, d, source, at);
        notes.push_back(source.Where(at) + ": " + QuoteInput(u.prefix + name) +
                        " is defined but not used");
      }
    }
    surfaces_.resize(surfaces);
    origins_.resize(surfaces);
    spec_.surfaces.resize(surfaces);
    ForgetInlinedCalls();
  }

  // [surfaces] NAME = "doc": NAME is a definition that is a surface.
  void ApplySurfaceDocs() {
    const ModelParts& parts = *unit().parts;
    for (size_t i = 0; i < parts.surface_docs.size(); ++i) {
      const std::string name = unit().prefix + parts.surface_docs[i].first;
      bool found = false;
      for (auto& s : spec_.surfaces) {
        if (s.name == name) {
          s.description = parts.surface_docs[i].second;
          found = true;
        }
      }
      if (!found) {
        std::vector<std::string> names;
        for (const auto& s : spec_.surfaces) names.push_back(s.name);
        FailAt(parts.surface_doc_places[i], 0,
               QuoteInput(name) + " is not a surface's name" + Suggest(name, names) +
                   " (a surface takes the name of the definition it is, as in flexing = theta > "
                   "a)");
      }
    }
  }

  std::vector<Unit>& units_;
  Unit* unit_ = nullptr;
  ModelSpec spec_;
  struct ResetMap {
    std::vector<int> nodes;  // the new value of every state
    std::string text;
  };
  std::vector<int> walls_;
  std::vector<const SourceText*> wall_sources_;  // per wall: its c
  std::vector<std::pair<int, ResetMap>> reset_maps_;  // per reset: its guard's surface index
  std::vector<int> init_;
  std::vector<std::string> init_origins_;  // per state: "file:line:column" of its init, or empty
  Graph graph_;
  std::vector<std::string> resolving_;
  std::vector<const Definition*> resolved_;  // in the order their nodes were found
  std::vector<std::string> calling_;
  std::vector<std::string> call_sites_;  // "file:line:column" of each function call being inlined
  // The node of each call inlined: by function (prefixed), argument nodes and smooth.
  using InlineKey = std::tuple<std::string, std::vector<int>, bool>;
  std::map<InlineKey, int> inlined_;
  long expanded_ = 0;  // Resolve steps so far
  std::vector<int> surfaces_;
  std::vector<std::string> origins_;
  std::set<int> truths_;  // nodes made by and, or, not: 0 or 1 (see IsTruth)
  int depth_ = 0;
};

}  // namespace

CompiledModel BuildModel(ModelParts parts) {
  std::vector<Unit> units(1);
  units[0].parts = &parts;
  return Builder(units).BuildOne();
}

std::string DidYouMean(const std::string& name, const std::vector<std::string>& known) {
  return Suggest(name, known);
}

std::string WhyReserved(const std::string& name) {
  if (name == "t") return "'t' is the time, and models are autonomous";
  if (name == "pi") return "'pi' is predefined";
  if (FindBuiltin(name) != nullptr) return QuoteInput(name) + " is a built-in function";
  for (const char* keyword : kKeywords) {
    if (name == keyword) return QuoteInput(name) + " is a keyword";
  }
  return "";
}

namespace {

// "knee.U1" as (instance, state), or an InputError at the target's place.
std::pair<int, int> FindTarget(const NetworkParts& parts, const CouplingParts& c) {
  const size_t dot = c.target.find('.');
  std::vector<std::string> names;
  for (const InstanceParts& instance : parts.instances) {
    for (const StateInfo& s : instance.parts.spec.states) names.push_back(instance.name + "." + s.name);
  }
  for (size_t i = 0; dot != std::string::npos && i < parts.instances.size(); ++i) {
    if (parts.instances[i].name != c.target.substr(0, dot)) continue;
    const int state = parts.instances[i].parts.spec.StateIndex(c.target.substr(dot + 1));
    if (state >= 0) return {static_cast<int>(i), state};
  }
  FailAt(c.target_place, 0, "coupling " + QuoteInput(c.name) + ": target " + QuoteInput(c.target) +
                                " is not an instance's state (INSTANCE.STATE)" +
                                Suggest(c.target, names));
}

}  // namespace

CompiledNetwork BuildNetwork(NetworkParts parts) {
  CompiledNetwork out;
  // Each instance on its own first: its errors then name its own file's names.
  for (const InstanceParts& instance : parts.instances) out.alone.push_back(BuildModel(instance.parts));
  const std::string& time_unit = parts.instances[0].parts.spec.time_unit;
  for (const InstanceParts& instance : parts.instances) {
    if (instance.parts.spec.time_unit != time_unit) {
      throw InputError(parts.definitions.file + ": instances " + QuoteInput(parts.instances[0].name) +
                       " and " + QuoteInput(instance.name) + " measure time in different units (" +
                       QuoteInput(time_unit) + ", " + QuoteInput(instance.parts.spec.time_unit) + ")");
    }
  }

  ModelParts own;
  own.spec.parameters = parts.spec.parameters;
  own.spec.parameters.push_back({kCouplingScale, 1.0, "1",
                                 "multiplies every coupling term (the weak coupling theory is "
                                 "its first order)",
                                 ParameterDomain::kNonNegative});
  own.equations = parts.definitions;
  std::vector<Unit> units(parts.instances.size() + 1);
  Unit& network = units.back();
  network.parts = &own;
  for (size_t i = 0; i < parts.instances.size(); ++i) {
    units[i].parts = &parts.instances[i].parts;
    units[i].prefix = parts.instances[i].name + ".";
    network.instances[parts.instances[i].name] = &units[i];
  }

  Builder builder(units);
  std::vector<int> field = builder.CollectAndResolve();
  Graph& graph = builder.graph();
  const int scale = graph.Param(network.first_parameter + static_cast<int>(own.spec.parameters.size()) - 1);
  for (const CouplingParts& c : parts.couplings) {
    const auto [driven, state] = FindTarget(parts, c);
    const int term = graph.Binary(Op::kMul, scale, builder.ResolveTerm(network, c.term));
    // The states it reads, directly or through the surfaces whose sides it reads.
    std::vector<int> roots{term};
    for (int k : graph.SidesRead(term)) roots.push_back(builder.SurfaceNode(k));
    std::set<int> others;
    for (int id : graph.Reached(roots, false)) {
      if (graph[id].op != Op::kState) continue;
      for (size_t i = 0; i < units.size() - 1; ++i) {
        const Unit& u = units[i];
        const int local = graph[id].index - u.first_state;
        if (static_cast<int>(i) != driven && local >= 0 &&
            local < static_cast<int>(u.spec().states.size())) {
          others.insert(static_cast<int>(i));
        }
      }
    }
    const std::string coupling = "coupling " + QuoteInput(c.name);
    if (others.empty()) {
      // It may name another instance's state whose value it does not depend on (0 * a.x).
      std::string named;
      for (size_t i = 0; i < parts.instances.size() && named.empty(); ++i) {
        const std::string prefix = parts.instances[i].name + ".";
        const size_t at = c.term.text.find(prefix);
        if (static_cast<int>(i) != driven && at != std::string::npos &&
            (at == 0 || !(std::isalnum(static_cast<unsigned char>(c.term.text[at - 1])) ||
                          c.term.text[at - 1] == '_' || c.term.text[at - 1] == '.'))) {
          named = parts.instances[i].name;
        }
      }
      FailAt(c.term, 0,
             coupling + " reads no state of an instance other than " +
                 QuoteInput(parts.instances[driven].name) + ", its target's" +
                 (named.empty() ? std::string()
                                : ": it names " + QuoteInput(named) +
                                      "'s states, but its value does not depend on them (a "
                                      "factor of zero?)"));
    }
    if (others.size() > 1) {
      FailAt(c.term, 0, coupling + " reads the states of more than one other instance: a "
                                   "coupling term couples two (write one term per pathway)");
    }
    const int target = units[driven].first_state + state;
    field[target] = graph.Binary(Op::kAdd, field[target], term);
    CouplingLayout layout;
    layout.info.name = c.name;
    layout.info.doc = c.doc;
    layout.info.where = c.term.Where(0);
    layout.info.target_state = target;
    layout.info.driven = driven;
    layout.info.driver = *others.begin();
    layout.info.surfaces = graph.SidesRead(term);
    layout.term = Tape::Of(graph, {term});
    out.couplings.push_back(std::move(layout));
  }

  ModelSpec& spec = builder.spec();
  spec.name = parts.spec.name;
  spec.title = parts.spec.title;
  spec.time_unit = time_unit;
  spec.default_t_end = parts.spec.default_t_end;
  spec.plot_panels = parts.spec.plot_panels;
  spec.phase_reference = units[parts.phase_instance].phase;
  // By default each instance's own panels (one per state if it has none), instances of one
  // model drawn together: a chain of 16 joints gets the joint's 5 panels, not 80.
  if (parts.spec.plot_panels.empty()) {
    // An instance's model and own layout -> where that layout's panels begin.
    std::map<std::pair<std::string, std::vector<std::vector<std::string>>>, size_t> first_panel;
    for (size_t i = 0; i < parts.instances.size(); ++i) {
      const ModelSpec& own_spec = parts.instances[i].parts.spec;
      std::vector<std::vector<std::string>> panels = own_spec.plot_panels;
      if (panels.empty()) {
        for (const StateInfo& s : own_spec.states) panels.push_back({s.name});
      }
      const auto [at, first] =
          first_panel.emplace(std::pair(own_spec.name, panels), spec.plot_panels.size());
      if (first) spec.plot_panels.resize(spec.plot_panels.size() + panels.size());
      for (size_t k = 0; k < panels.size(); ++k) {
        for (const std::string& s : panels[k]) {
          spec.plot_panels[at->second + k].push_back(units[i].prefix + s);
        }
      }
    }
  }
  out.composite = builder.Finish(field);

  for (size_t i = 0; i < parts.instances.size(); ++i) {
    const Unit& u = units[i];
    NetworkInstance layout;
    layout.name = parts.instances[i].name;
    layout.model = parts.instances[i].model;
    layout.first_state = u.first_state;
    layout.num_states = static_cast<int>(u.spec().states.size());
    layout.first_parameter = u.first_parameter;
    layout.num_parameters = static_cast<int>(u.spec().parameters.size());
    layout.first_choice = u.first_choice;
    layout.num_choices = static_cast<int>(u.spec().choices.size());
    layout.phase = u.phase;
    out.instances.push_back(std::move(layout));
  }
  return out;
}

}  // namespace nsprc::model_file
