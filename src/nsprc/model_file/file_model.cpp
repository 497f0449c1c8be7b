#include "nsprc/model_file/file_model.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "nsprc/model/autodiff_model.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model/network.h"
#include "nsprc/model_file/builtin_model_files.h"
#include "nsprc/model_file/model_digest.h"
#include "nsprc/model_file/model_file_reader.h"
#include "nsprc/model_file/network_file_reader.h"
#include "nsprc/model_file/tape.h"

namespace nsprc {
namespace {

// An InputError at the initial value of the first state of x0 that is not finite, saying at
// which parameters: those its program reads that differ from the file's (--set, --params), or
// the defaults. A state without an initial value starts at 0, so the one found has a place.
void CheckInitialState(const model_file::CompiledModel& model, const double* p, const double* x0) {
  const std::vector<ParameterInfo>& parameters = model.spec.parameters;
  for (size_t i = 0; i < model.spec.states.size(); ++i) {
    if (std::isfinite(x0[i])) continue;
    std::vector<std::string> changed;
    for (const model_file::Load& load : model.init.parameter_loads) {
      const ParameterInfo& parameter = parameters[load.index];
      if (p[load.index] == parameter.value) continue;
      changed.push_back(parameter.name + " = " + FormatNumber(p[load.index]));
    }
    // Programs load each parameter once; a network's may read many.
    constexpr size_t kListed = 3;
    std::string at = changed.empty() ? "at the default parameters" : "with ";
    for (size_t k = 0; k < changed.size() && k < kListed; ++k) at += (k > 0 ? ", " : "") + changed[k];
    if (changed.size() > kListed) at += " and " + std::to_string(changed.size() - kListed) + " more";
    throw InputError(model.init_origins[i] + ": the initial value of " +
                     QuoteInput(model.spec.states[i].name) + " is not finite " + at);
  }
}

// The equations of a compiled model file, for AutoDiffModel.
struct FileEquations {
  std::shared_ptr<const model_file::CompiledModel> model;
  // The field's Jacobian structure, from its tape: compressed Jacobians for networks.
  std::shared_ptr<const JacobianColoring> coloring;

  const JacobianColoring* FieldColoring() const { return coloring.get(); }

  template <class T>
  void Field(const DiscreteState& d, const T* x, const T* p, T* f) const {
    model->field.Run(d, x, p, f);
  }
  template <class T>
  T Surface(int k, const DiscreteState& d, const T* x, const T* p) const {
    T g;
    model->surfaces[k].Run(d, x, p, &g);
    return g;
  }
  void Surfaces(const DiscreteState& d, const double* x, const double* p, double* g) const {
    model->all_surfaces.Run(d, x, p, g);
  }
  double FieldRow(int i, const DiscreteState& d, const double* x, const double* p) const {
    double f;
    model->field_rows[i].Run(d, x, p, &f);
    return f;
  }
  template <class T>
  T Wall(int j, const DiscreteState& d, const T* x, const T* p) const {
    T c;
    model->walls[j].Run(d, x, p, &c);
    return c;
  }
  template <class T>
  void Reset(int k, const DiscreteState& d, const T* x, const T* p, T* x_after) const {
    model->resets[k].Run(d, x, p, x_after);
  }
  // The parameters set may leave it undefined (init = "1/p" with p = 0).
  void InitialState(const double* p, double* x0) const {
    DiscreteState none;
    model->init.Run<double>(none, nullptr, p, x0);
    CheckInitialState(*model, p, x0);
  }
};


// A network's composite model shows the network through this.
class FileNetworkView final : public NetworkView {
 public:
  explicit FileNetworkView(std::shared_ptr<const model_file::CompiledNetwork> network)
      : network_(std::move(network)) {
    for (const auto& c : network_->couplings) couplings_.push_back(c.info);
  }
  const std::vector<NetworkInstance>& instances() const override { return network_->instances; }
  const std::vector<CouplingTermInfo>& couplings() const override { return couplings_; }

  std::unique_ptr<HybridModel> Alone(int i, const HybridModel& composite) const override {
    const NetworkInstance& instance = network_->instances[i];
    auto model = ModelFromCompiled(network_->alone[i]);
    const ModelSpec& spec = model->spec();
    for (int j = 0; j < instance.num_parameters; ++j) {
      model->SetParameter(spec.parameters[j].name,
                          composite.parameters()[instance.first_parameter + j]);
    }
    for (int c = 0; c < instance.num_choices; ++c) {
      const ChoiceInfo& choice = composite.spec().choices[instance.first_choice + c];
      model->SetChoice(spec.choices[c].name,
                       choice.values[composite.choices()[instance.first_choice + c]]);
    }
    return model;
  }

  double Coupling(int k, const DiscreteState& d, const double* x, const double* p) const override {
    double g = 0.0;
    network_->couplings[k].term.Run(d, x, p, &g);
    return g;
  }

  // The term's program and its surfaces' programs with every state read as the driven's or the
  // driver's own, every parameter as its value, every choice as the one made, every side as the
  // term's surface it reads: two terms of one pathway repeated along a chain give one text.
  std::string TermKey(int k, const HybridModel& composite) const override {
    const model_file::CouplingLayout& term = network_->couplings[k];
    const CouplingTermInfo& info = term.info;
    const NetworkInstance& driven = network_->instances[info.driven];
    const NetworkInstance& driver = network_->instances[info.driver];
    std::ostringstream key;
    key.precision(17);
    auto state = [&](int i) {
      if (i >= driven.first_state && i < driven.first_state + driven.num_states) {
        return "d" + std::to_string(i - driven.first_state);
      }
      if (i >= driver.first_state && i < driver.first_state + driver.num_states) {
        return "D" + std::to_string(i - driver.first_state);
      }
      return "x" + std::to_string(i);  // another instance's: shared with no other term
    };
    auto surface = [&](int s) {
      const auto at = std::find(info.surfaces.begin(), info.surfaces.end(), s);
      return at != info.surfaces.end() ? "s" + std::to_string(at - info.surfaces.begin())
                                       : "S" + std::to_string(s);
    };
    // Each program in a canonical order, depth first from its outputs, operands before their
    // users and numbered as they are first met: the same expressions give the same key however
    // the shared graph numbered their nodes (a chain's terms meet its constants in other orders).
    auto program = [&](const model_file::Tape& tape) {
      std::vector<int> canonical(tape.code.size(), -1);
      int next = 0;
      std::vector<std::pair<int, bool>> stack;  // register, operands done
      auto visit = [&](int root) {
        stack.emplace_back(root, false);
        while (!stack.empty()) {
          auto [r, done] = stack.back();
          stack.pop_back();
          if (r < 0 || canonical[r] >= 0) continue;
          const model_file::Instruction& in = tape.code[r];
          if (!done) {
            stack.emplace_back(r, true);
            for (int v = in.choice_count - 1; v >= 0; --v) {
              stack.emplace_back(tape.choice_registers[in.first_choice + v], false);
            }
            for (int operand : {in.c, in.b, in.a}) stack.emplace_back(operand, false);
            continue;
          }
          canonical[r] = next++;
          auto id = [&](int operand) { return operand < 0 ? -1 : canonical[operand]; };
          key << static_cast<int>(in.op) << ',' << id(in.a) << ',' << id(in.b) << ',' << id(in.c)
              << ',';
          switch (in.op) {
            case model_file::Op::kConst: key << in.value; break;
            case model_file::Op::kPowConst: key << in.value; break;
            case model_file::Op::kState: key << state(in.index); break;
            case model_file::Op::kParam: key << composite.parameters()[in.index]; break;
            case model_file::Op::kSide: key << surface(in.index) << in.value; break;
            case model_file::Op::kChoice:
              key << id(tape.choice_registers[in.first_choice + composite.choices()[in.index]]);
              break;
            default: break;
          }
          key << ';';
        }
      };
      for (int out : tape.outputs) {
        visit(out);
        key << "o" << canonical[out] << ';';
      }
      key << '|';
    };
    key << "t" << info.target_state - driven.first_state << '|';
    program(term.term);
    for (int s : info.surfaces) program(network_->composite.surfaces[s]);
    return key.str();
  }

 private:
  std::shared_ptr<const model_file::CompiledNetwork> network_;
  std::vector<CouplingTermInfo> couplings_;
};

struct NetworkEquations : FileEquations {
  std::shared_ptr<const FileNetworkView> view;
  const NetworkView* Network() const { return view.get(); }
};

}  // namespace

std::string ReadModelFileText(const std::string& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) {
    throw InputError("model file " + QuoteInput(path) + " does not exist");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError("model file " + QuoteInput(path) + " is a folder, not a file");
  }
  if (!std::filesystem::is_regular_file(status)) {  // a pipe would block, a device never end
    throw InputError("model file " + QuoteInput(path) + " is not a regular file");
  }
  // Read as TOML it would fail on its first line, saying nothing of what it is.
  if (IsXppautFileName(path)) {
    const std::string toml = std::filesystem::path(path).replace_extension(".toml").string();
    throw InputError(QuotePath(path) + " is an XPPAUT file: convert it first with nsprc import-ode " +
                     ShellWord(path) + " -o " + ShellWord(toml));
  }
  if (std::filesystem::file_size(path, error) > kLargestModelFile) {
    throw InputError("model file " + QuoteInput(path) + " is larger than 4 MB");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError("model file " + QuoteInput(path) + " cannot be read");
  return text.str();
}

bool IsXppautFileName(std::string_view name) {
  if (name.size() < 4) return false;
  const std::string_view end = name.substr(name.size() - 4);
  return end[0] == '.' && std::tolower(static_cast<unsigned char>(end[1])) == 'o' &&
         std::tolower(static_cast<unsigned char>(end[2])) == 'd' &&
         std::tolower(static_cast<unsigned char>(end[3])) == 'e';
}

bool IsModelFilePath(std::string_view name) {
  return name.ends_with(".toml") || IsXppautFileName(name) ||
         name.find('/') != std::string_view::npos;
}

namespace {

// The spec's initial state at the default parameters (the model recomputes it when they change).
void SetInitialState(model_file::CompiledModel& compiled) {
  Vector p(compiled.spec.parameters.size());
  for (size_t i = 0; i < compiled.spec.parameters.size(); ++i) p[i] = compiled.spec.parameters[i].value;
  compiled.spec.initial_state.assign(compiled.spec.states.size(), 0.0);
  DiscreteState none;
  compiled.init.Run<double>(none, nullptr, p.data(), compiled.spec.initial_state.data());
  CheckInitialState(compiled, p.data(), compiled.spec.initial_state.data());
}

// An instance's model: a built-in one's file, or a model file relative to the network's folder.
model_file::ModelParts InstanceModelParts(const std::string& model, const std::string& network_file) {
  std::string text, file;
  if (IsModelFilePath(model)) {
    file = (std::filesystem::path(network_file).parent_path() / model).lexically_normal().string();
    text = ReadModelFileText(file);
  } else if (const auto* builtin = model_file::FindBuiltinModelFile(model)) {
    file = builtin->path;
    text = builtin->text;
  } else {
    std::string known;
    for (const auto& f : model_file::BuiltinModelFiles()) known += (known.empty() ? "" : ", ") + std::string(f.name);
    throw InputError("unknown model " + QuoteInput(model) + " (a model file, or one of " + known + ")");
  }
  if (model_file::IsNetworkFormat(model_file::FileFormat(text, file))) {
    throw InputError(file + " is a network: an instance is a model");
  }
  return model_file::ReadModelParts(text, file);
}

}  // namespace

model_file::CompiledModel CompileModelText(std::string_view text, const std::string& file) {
  model_file::CompiledModel compiled = model_file::BuildModel(model_file::ReadModelParts(text, file));
  SetInitialState(compiled);
  return compiled;
}

model_file::CompiledNetwork CompileNetworkText(std::string_view text, const std::string& file) {
  model_file::CompiledNetwork network = model_file::BuildNetwork(
      model_file::ReadNetworkParts(text, file, &InstanceModelParts));
  SetInitialState(network.composite);
  for (model_file::CompiledModel& alone : network.alone) SetInitialState(alone);
  return network;
}

model_file::CompiledNetwork CompileNetworkFile(const std::string& path) {
  return CompileNetworkText(ReadModelFileText(path), path);
}

bool IsNetworkFile(const std::string& path) {
  try {
    return model_file::IsNetworkFormat(model_file::FileFormat(ReadModelFileText(path), path));
  } catch (const InputError&) {
    return false;
  }
}

std::shared_ptr<const JacobianColoring> FieldColoringOf(const model_file::CompiledModel& model) {
  const int n = static_cast<int>(model.spec.states.size());
  return std::make_shared<const JacobianColoring>(
      JacobianColoring::FromRows(n, model.field.OutputStates(n)));
}

std::unique_ptr<HybridModel> ModelFromCompiled(model_file::CompiledModel compiled) {
  ModelSpec spec = compiled.spec;
  spec.definition_digest = model_file::DefinitionDigest(compiled);
  auto shared = std::make_shared<const model_file::CompiledModel>(std::move(compiled));
  return std::make_unique<AutoDiffModel<FileEquations>>(
      std::move(spec), FileEquations{shared, FieldColoringOf(*shared)});
}

std::unique_ptr<HybridModel> ModelFromNetwork(model_file::CompiledNetwork network) {
  ModelSpec spec = network.composite.spec;
  spec.definition_digest = model_file::DefinitionDigest(network.composite);
  auto shared = std::make_shared<const model_file::CompiledNetwork>(std::move(network));
  NetworkEquations equations;
  equations.model = std::shared_ptr<const model_file::CompiledModel>(shared, &shared->composite);
  equations.coloring = FieldColoringOf(shared->composite);
  equations.view = std::make_shared<const FileNetworkView>(shared);
  return std::make_unique<AutoDiffModel<NetworkEquations>>(std::move(spec), std::move(equations));
}

std::unique_ptr<HybridModel> ModelFromText(std::string_view text, const std::string& file) {
  return ModelFromCompiled(CompileModelText(text, file));
}

model_file::CompiledModel CompileModelFile(const std::string& path) {
  const std::string text = ReadModelFileText(path);
  if (model_file::IsNetworkFormat(model_file::FileFormat(text, path))) {
    return CompileNetworkText(text, path).composite;
  }
  return CompileModelText(text, path);
}

std::unique_ptr<HybridModel> LoadModelFile(const std::string& path) {
  const std::string text = ReadModelFileText(path);
  std::error_code error;
  const auto absolute = std::filesystem::absolute(path, error);
  const std::string source_file = error ? path : absolute.lexically_normal().string();
  if (model_file::IsNetworkFormat(model_file::FileFormat(text, path))) {
    model_file::CompiledNetwork network = CompileNetworkText(text, path);
    network.composite.spec.source_file = source_file;
    return ModelFromNetwork(std::move(network));
  }
  model_file::CompiledModel compiled = CompileModelText(text, path);
  compiled.spec.source_file = source_file;
  return ModelFromCompiled(std::move(compiled));
}

std::string DescribeCompiledModel(const model_file::CompiledModel& model) {
  const ModelSpec& s = model.spec;
  std::ostringstream out;
  out << s.name << ": " << s.title << " (time in " << s.time_unit << ", default run "
      << FormatNumber(s.default_t_end) << ")\n";
  out << "states (" << s.states.size() << "):\n";
  for (size_t i = 0; i < s.states.size(); ++i) {
    const StateInfo& x = s.states[i];
    out << "  " << x.name << " [" << x.unit << "] = " << FormatNumber(s.initial_state[i]);
    if (x.atol > 0) out << ", atol " << FormatNumber(x.atol);
    if (!x.description.empty()) out << "  " << x.description;
    out << "\n";
  }
  out << "parameters (" << s.parameters.size() << "):\n";
  for (const ParameterInfo& p : s.parameters) {
    out << "  " << p.name << " = " << FormatNumber(p.value) << " [" << p.unit << "]";
    if (!p.description.empty()) out << "  " << p.description;
    out << "\n";
  }
  if (!s.choices.empty()) {
    out << "choices (" << s.choices.size() << "):\n";
    for (const ChoiceInfo& c : s.choices) {
      out << "  " << c.name << " = " << c.values[c.value] << " (of";
      for (const std::string& v : c.values) out << " " << v;
      out << ")\n";
    }
  }
  out << "surfaces (" << s.surfaces.size() << "):\n";
  for (size_t k = 0; k < s.surfaces.size(); ++k) {
    const SurfaceInfo& g = s.surfaces[k];
    out << "  " << k + 1 << ". " << g.name << "  [" << ToString(g.kind)
        << (g.filippov ? ", may slide" : "") << "] g = "
        << model.surface_functions[k] << "  (" << model.surface_origins[k] << ")";
    if (!g.description.empty()) out << "  " << g.description;
    out << "\n";
    if (g.kind == SurfaceKind::kReset) {
      out << "     crossed " << (g.direction > 0 ? "rising" : "falling") << ": "
          << model.reset_maps[k] << "\n";
    }
  }
  out << "walls (" << s.walls.size() << "):\n";
  for (const WallInfo& w : s.walls) {
    out << "  " << w.name;
    if (!w.description.empty()) out << "  " << w.description;
    out << "\n";
  }
  const PhaseReference& phase = s.phase_reference;
  out << "phase zero: ";
  if (phase.liftoff_wall >= 0) {
    out << "liftoff from wall '" << s.walls[phase.liftoff_wall].name << "'\n";
  } else if (phase.sliding_exit) {
    out << "end of sliding along surface " << phase.surface + 1 << " ('"
        << s.surfaces[phase.surface].name << "'), into its "
        << (phase.direction > 0 ? "positive" : "negative") << " side\n";
  } else if (s.surfaces[phase.surface].kind == SurfaceKind::kReset) {
    out << "just after reset '" << s.surfaces[phase.surface].name << "'\n";
  } else {
    out << "surface " << phase.surface + 1 << " ('" << s.surfaces[phase.surface].name << "') crossed "
        << (phase.direction > 0 ? "rising" : "falling") << "\n";
  }
  for (const std::string& note : model.notes) out << "note: " << note << "\n";
  return out.str();
}

std::string DescribeCompiledNetwork(const model_file::CompiledNetwork& network) {
  const ModelSpec& s = network.composite.spec;
  std::ostringstream out;
  out << DescribeCompiledModel(network.composite);
  out << "instances (" << network.instances.size() << "):\n";
  for (const NetworkInstance& i : network.instances) {
    out << "  " << i.name << ": " << i.model << ", states " << i.first_state + 1 << " to "
        << i.first_state + i.num_states << "\n";
  }
  out << "coupling terms (" << network.couplings.size() << "):\n";
  for (const model_file::CouplingLayout& layout : network.couplings) {
    const CouplingTermInfo& c = layout.info;
    out << "  " << c.name << ": " << network.instances[c.driver].name << " -> "
        << s.states[c.target_state].name << "  (" << c.where << ")";
    if (!c.doc.empty()) out << "  " << c.doc;
    out << "\n";
  }
  return out.str();
}

}  // namespace nsprc
