#include "nsprc/model_file/model_builder.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <unordered_map>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model_file/equation_parser.h"
#include "nsprc/model_file/graph_text.h"

namespace nsprc::model_file {
namespace {

// Definitions referring to definitions (and functions to functions), with the expressions they
// are written in, nest at most this deep: a level of it takes up to 7 KB of stack under
// AddressSanitizer (1.3 KB in a release build), so this keeps within 4 MB of a thread's 8.
constexpr int kMaxResolveDepth = 500;
// A surface inside at most this many other conditions (each doubles its copies).
constexpr int kMaxNestedConditions = 10;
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

struct Definition {
  const Statement* statement = nullptr;  // not a choice's
  const SourceText* source = nullptr;
  int choice = -1;
  std::vector<const Statement*> alternatives;  // per value of the choice
  std::vector<const SourceText*> sources;
  int node = -1;
  bool resolving = false;
};

class Builder {
 public:
  explicit Builder(ModelParts& parts) : parts_(parts) {}

  CompiledModel Build() {
    Collect();
    CompiledModel out;
    std::vector<int> field(parts_.spec.states.size(), -1);
    for (const Statement& s : statements_) {
      if (s.kind != Statement::Kind::kEquation) continue;
      const int i = parts_.spec.StateIndex(s.name);
      field[i] = Resolve(s.body, parts_.equations, nullptr, false, "");
    }
    std::vector<int> walls;
    for (size_t j = 0; j < parts_.wall_c.size(); ++j) walls.push_back(WallNode(j));
    std::vector<int> init;
    for (size_t i = 0; i < parts_.init.size(); ++i) init.push_back(InitNode(i));
    ResolvePhase();
    CheckUnusedDefinitions(out.notes);
    ApplySurfaceDocs();

    out.field = Tape::Of(graph_, field);
    for (int g : surfaces_) out.surfaces.push_back(Tape::Of(graph_, {g}));
    for (int c : walls) out.walls.push_back(Tape::Of(graph_, {c}));
    out.init = Tape::Of(graph_, init);
    for (int g : surfaces_) out.surface_functions.push_back(GraphText(graph_, g, parts_.spec));
    out.surface_origins = origins_;
    out.spec = std::move(parts_.spec);
    return out;
  }

 private:
  // --- the statements and the names they define ---

  void Collect() {
    statements_ = ParseEquations(parts_.equations);
    std::set<std::string> reserved;
    for (const auto& s : parts_.spec.states) reserved.insert(s.name);
    for (const auto& p : parts_.spec.parameters) reserved.insert(p.name);
    for (const Statement& s : statements_) {
      const auto fail = [&](const std::string& message) {
        FailAt(parts_.equations, s.begin, message);
      };
      if (s.kind == Statement::Kind::kEquation) {
        const int i = parts_.spec.StateIndex(s.name);
        if (i < 0) {
          fail(QuoteInput(s.name) + " is not a state" + Suggest(s.name, StateNames()));
        }
        if (!equation_of_.emplace(s.name, &s).second) {
          fail("state " + QuoteInput(s.name) + " has a second equation");
        }
        continue;
      }
      CheckNewName(s.name, reserved, parts_.equations, s.begin);
      reserved.insert(s.name);
      if (s.kind == Statement::Kind::kFunction) {
        functions_.emplace(s.name, &s);
      } else {
        definitions_.emplace(s.name, Definition{&s, &parts_.equations});
      }
    }
    for (const auto& state : parts_.spec.states) {
      if (equation_of_.count(state.name) == 0) {
        FailAt(parts_.equations, parts_.equations.text.size(),
               "state " + QuoteInput(state.name) + " has no equation (write " + state.name +
                   "' = ...)");
      }
    }
    CollectChoices(reserved);
  }

  // Each value of a choice defines the same names; a name then stands for the choice between
  // them.
  void CollectChoices(std::set<std::string>& reserved) {
    choice_statements_.resize(parts_.choice_equations.size());
    for (size_t c = 0; c < parts_.choice_equations.size(); ++c) {
      const ChoiceInfo& choice = parts_.spec.choices[c];
      std::vector<std::string> first_names;
      choice_statements_[c].reserve(parts_.choice_equations[c].size());  // pointers stay valid
      for (size_t v = 0; v < parts_.choice_equations[c].size(); ++v) {
        const SourceText& source = parts_.choice_equations[c][v];
        choice_statements_[c].push_back(ParseEquations(source));
        std::vector<std::string> names;
        for (const Statement& s : choice_statements_[c][v]) {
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
            definitions_.emplace(s.name, d);
          }
          auto it = definitions_.find(s.name);
          if (it == definitions_.end() || it->second.choice != static_cast<int>(c)) {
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
    if (name == "t") {
      FailAt(source, at, "'t' is time, which models do not use (they are autonomous)");
    }
    if (name == "pi" || FindBuiltin(name) != nullptr || name == "if" || name == "then" ||
        name == "else" || name == "and" || name == "or" || name == "not") {
      FailAt(source, at, QuoteInput(name) + " is a built-in name");
    }
    if (reserved.count(name) != 0) {
      FailAt(source, at, QuoteInput(name) + " is already defined (a state, parameter, "
                                            "definition or function)");
    }
  }

  std::vector<std::string> StateNames() const {
    std::vector<std::string> names;
    for (const auto& s : parts_.spec.states) names.push_back(s.name);
    return names;
  }

  std::vector<std::string> KnownNames() const {
    std::vector<std::string> names = StateNames();
    for (const auto& p : parts_.spec.parameters) names.push_back(p.name);
    for (const auto& [name, d] : definitions_) names.push_back(name);
    for (const auto& [name, f] : functions_) names.push_back(name);
    for (const auto& b : kBuiltins) names.push_back(b.name);
    names.push_back("pi");
    return names;
  }

  static std::string Suggest(const std::string& name, const std::vector<std::string>& known) {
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

  // --- expressions ---

  struct Scope {
    const std::vector<std::string>* names;
    std::vector<int> nodes;
  };

  struct DepthGuard {
    DepthGuard(Builder& b, const SourceText& source, size_t at) : builder(b) {
      if (++builder.depth_ > kMaxResolveDepth) {
        FailAt(source, at, "definitions and functions nest too deeply here");
      }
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
        return s.name == "-" ? graph_.Negate(a) : graph_.Binary(Op::kSub, graph_.Const(1), a);
      }
      case Syntax::Kind::kIf: {
        const int condition = Resolve(s.args[0], source, scope, smooth, "");
        if (!smooth && graph_[condition].state_dependent) {
          FailAt(source, s.args[0].begin,
                 "the condition of 'if' must be a comparison (such as x > 0) or combine "
                 "comparisons with and, or, not");
        }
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
    if (op == "and") return graph_.Binary(Op::kMul, a, b);
    if (op == "or") {
      return graph_.Binary(Op::kSub, graph_.Binary(Op::kAdd, a, b), graph_.Binary(Op::kMul, a, b));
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
    if (const int i = parts_.spec.StateIndex(s.name); i >= 0) return graph_.State(i);
    if (const int i = parts_.spec.ParameterIndex(s.name); i >= 0) return graph_.Param(i);
    if (s.name == "pi") return graph_.Const(std::numbers::pi);
    if (s.name == "t") {
      FailAt(source, s.begin, "time 't' cannot appear in a model: models are autonomous (make "
                              "time a state with t' = 1 if you need it)");
    }
    if (auto it = definitions_.find(s.name); it != definitions_.end()) {
      return DefinitionNode(s.name, it->second, source, s.begin);
    }
    if (functions_.count(s.name) != 0 || FindBuiltin(s.name) != nullptr) {
      FailAt(source, s.begin, QuoteInput(s.name) + " is a function: call it with arguments");
    }
    FailAt(source, s.begin, "unknown name " + QuoteInput(s.name) + Suggest(s.name, KnownNames()));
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
        same = parts_.spec.surfaces[first_new[v] + i].kind == parts_.spec.surfaces[first_new[0] + i].kind;
      }
    }
    if (!same) return graph_.Choice(d.choice, std::move(values));
    for (size_t i = 0; i < count; ++i) {
      const int merged = static_cast<int>(first_new[0] + i);
      std::vector<int> functions{surfaces_[merged]};
      for (size_t v = 1; v < values.size(); ++v) {
        const int other = static_cast<int>(first_new[v] + i);
        functions.push_back(surfaces_[other]);
        values[v] = graph_.RenameSurface(values[v], other, merged);
      }
      surfaces_[merged] = graph_.Choice(d.choice, std::move(functions));
    }
    surfaces_.resize(first_new[1]);
    origins_.resize(first_new[1]);
    parts_.spec.surfaces.resize(first_new[1]);
    return graph_.Choice(d.choice, std::move(values));
  }

  int ResolveCall(const Syntax& s, const SourceText& source, const Scope* scope, bool smooth,
                  const std::string& hint) {
    const int given = static_cast<int>(s.args.size());
    if (auto it = functions_.find(s.name); it != functions_.end()) {
      const Statement& f = *it->second;
      if (given != static_cast<int>(f.parameters.size())) {
        FailAt(source, s.begin, "function " + QuoteInput(s.name) + " takes " +
                                    std::to_string(f.parameters.size()) + " arguments, got " +
                                    std::to_string(given));
      }
      if (std::find(calling_.begin(), calling_.end(), s.name) != calling_.end()) {
        FailAt(source, s.begin, "function " + QuoteInput(s.name) + " calls itself");
      }
      Scope inner{&f.parameters, {}};
      for (const Syntax& arg : s.args) inner.nodes.push_back(Resolve(arg, source, scope, smooth, ""));
      calling_.push_back(s.name);
      call_sites_.push_back(source.Where(s.begin));
      const int node = Resolve(f.body, parts_.equations, &inner, smooth, hint);
      call_sites_.pop_back();
      calling_.pop_back();
      return node;
    }
    const BuiltinFunction* b = FindBuiltin(s.name);
    if (b == nullptr) {
      if (parts_.spec.StateIndex(s.name) >= 0 || parts_.spec.ParameterIndex(s.name) >= 0 ||
          definitions_.count(s.name) != 0) {
        FailAt(source, s.begin, QuoteInput(s.name) + " is not a function (write * to multiply)");
      }
      FailAt(source, s.begin, "unknown function " + QuoteInput(s.name) + Suggest(s.name, KnownNames()));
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

  // A surface's name and place. Inside a function the body's text names the arguments, not what
  // they are at this call, so the surface is named by its function and placed at the outermost
  // call.
  Origin OriginOf(const SourceText& source, size_t at, const std::string& hint,
                  std::string text_name, int left, int right) const {
    Origin origin{hint.empty() ? std::move(text_name) : hint, source.Where(at)};
    if (call_sites_.empty()) return origin;
    origin.where = call_sites_.front();
    if (hint.empty()) {
      origin.name = GraphText(graph_, left, parts_.spec) + " = " +
                    (right < 0 ? std::string(1, '0') : GraphText(graph_, right, parts_.spec));
    }
    return origin;
  }

  // `above` where g >= 0, else `below`. On the state, by a switching surface g = 0 and the
  // frozen side; a g that reads other surfaces' sides is split into one surface per branch, so
  // that each surface is a function of the state alone.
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
    std::string outer = parts_.spec.surfaces[k].name;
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
      SurfaceInfo& info = parts_.spec.surfaces[k];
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
    parts_.spec.surfaces.push_back({name, kind, ""});
    surfaces_.push_back(g);
    origins_.push_back(origin.where);
    return {static_cast<int>(surfaces_.size()) - 1, +1};
  }

  bool HasSurfaceNamed(const std::string& name) const {
    for (const auto& s : parts_.spec.surfaces) {
      if (s.name == name) return true;
    }
    return false;
  }

  // --- walls, initial state, phase ---

  int WallNode(size_t j) {
    const SourceText& source = parts_.wall_c[j];
    const Syntax syntax = ParseExpression(source);
    const int c = Resolve(syntax, source, nullptr, false, "");
    const std::string wall = "wall " + QuoteInput(parts_.spec.walls[j].name);
    if (!graph_[c].state_dependent) FailAt(source, 0, wall + ": c does not depend on the state");
    if (graph_[c].side_dependent) {
      FailAt(source, 0, wall + ": c must be affine in the states, without min, max, abs, if or "
                               "comparisons");
    }
    int bad = -1;
    if (!graph_.IsAffine(c, &bad)) {
      FailAt(source, 0, wall + ": c is not affine in the states: " +
                            QuoteInput(GraphText(graph_, bad, parts_.spec)));
    }
    return c;
  }

  int InitNode(size_t i) {
    const SourceText& source = parts_.init[i];
    if (source.text.empty()) return graph_.Const(0.0);
    const Syntax syntax = ParseExpression(source);
    const int node = Resolve(syntax, source, nullptr, false, "");
    if (graph_[node].state_dependent || graph_[node].side_dependent) {
      FailAt(source, 0, "the initial value of " + QuoteInput(parts_.spec.states[i].name) +
                            " depends on the state: give a number or an expression of "
                            "parameters");
    }
    // The initial state is computed from the parameters alone, without the choices.
    if (!Tape::Of(graph_, {node}).choice_registers.empty()) {
      FailAt(source, 0, "the initial value of " + QuoteInput(parts_.spec.states[i].name) +
                            " depends on a choice: give a number or an expression of parameters");
    }
    return node;
  }

  void ResolvePhase() {
    PhaseReference& phase = parts_.spec.phase_reference;
    if (!parts_.phase_liftoff.empty()) {
      for (size_t j = 0; j < parts_.spec.walls.size(); ++j) {
        if (parts_.spec.walls[j].name == parts_.phase_liftoff) phase.liftoff_wall = static_cast<int>(j);
      }
      if (phase.liftoff_wall < 0) {
        std::vector<std::string> names;
        for (const auto& w : parts_.spec.walls) names.push_back(w.name);
        FailAt(parts_.phase_place, 0, "phase liftoff " + QuoteInput(parts_.phase_liftoff) +
                                          " is not a wall" + Suggest(parts_.phase_liftoff, names));
      }
      return;
    }
    const SourceText& source = parts_.phase_surface;
    const Syntax syntax = ParseExpression(source);
    const int g = Resolve(syntax, source, nullptr, false, "");
    const Node& n = graph_[g];
    // A comparison's definition: phase zero where its surface is crossed toward true.
    if (n.op == Op::kSide && graph_.IsConst(n.a) && graph_.IsConst(n.b)) {
      const double toward = graph_.ConstValue(n.a) > graph_.ConstValue(n.b) ? 1.0 : -1.0;
      phase.surface = n.index;
      phase.direction = static_cast<int>(n.value * toward) * parts_.phase_direction;
      return;
    }
    if (!n.state_dependent) FailAt(source, 0, "the phase surface does not depend on the state");
    if (n.side_dependent) {
      FailAt(source, 0, "the phase surface must be a smooth function of the state (no min, max, "
                        "abs, if or comparisons inside)");
    }
    const auto [k, sense] =
        SurfaceFor(g, SurfaceKind::kMarker, {TextOf(source, syntax) + " = 0", source.Where(0)});
    phase.surface = k;
    phase.direction = sense * parts_.phase_direction;
  }

  // Definitions no output uses are still checked (names, cycles); surfaces found only in them
  // are dropped.
  void CheckUnusedDefinitions(std::vector<std::string>& notes) {
    const size_t surfaces = surfaces_.size();
    for (auto& [name, d] : definitions_) {
      if (d.node >= 0) continue;
      const SourceText& source = d.choice < 0 ? *d.source : *d.sources[0];
      const size_t at = d.choice < 0 ? d.statement->begin : d.alternatives[0]->begin;
      DefinitionNode(name, d, source, at);
      notes.push_back(source.Where(at) + ": " + QuoteInput(name) + " is defined but not used");
    }
    surfaces_.resize(surfaces);
    origins_.resize(surfaces);
    parts_.spec.surfaces.resize(surfaces);
  }

  // [surfaces] NAME = "doc": NAME is a definition that is a surface.
  void ApplySurfaceDocs() {
    for (size_t i = 0; i < parts_.surface_docs.size(); ++i) {
      const auto& [name, doc] = parts_.surface_docs[i];
      bool found = false;
      for (auto& s : parts_.spec.surfaces) {
        if (s.name == name) {
          s.description = doc;
          found = true;
        }
      }
      if (!found) {
        std::vector<std::string> names;
        for (const auto& s : parts_.spec.surfaces) names.push_back(s.name);
        FailAt(parts_.surface_doc_places[i], 0,
               QuoteInput(name) + " is not a surface's name" + Suggest(name, names) +
                   " (a surface takes the name of the definition it is, as in flexing = theta > "
                   "a)");
      }
    }
  }

  ModelParts& parts_;
  Graph graph_;
  std::vector<Statement> statements_;
  std::vector<std::vector<std::vector<Statement>>> choice_statements_;
  std::map<std::string, const Statement*> equation_of_;
  std::map<std::string, const Statement*> functions_;
  std::map<std::string, Definition> definitions_;
  std::vector<std::string> resolving_;
  std::vector<const Definition*> resolved_;  // in the order their nodes were found
  std::vector<std::string> calling_;
  std::vector<std::string> call_sites_;  // "file:line:column" of each function call being inlined
  std::vector<int> surfaces_;
  std::vector<std::string> origins_;
  int depth_ = 0;
};

}  // namespace

CompiledModel BuildModel(ModelParts parts) { return Builder(parts).Build(); }

}  // namespace nsprc::model_file
