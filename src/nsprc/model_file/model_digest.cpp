#include "nsprc/model_file/model_digest.h"

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace nsprc::model_file {
namespace {

class Fnv1a {
 public:
  void Bytes(const void* data, size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) hash_ = (hash_ ^ bytes[i]) * 0x100000001b3ULL;
  }
  void Int(long long v) { Bytes(&v, sizeof v); }
  void Double(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    Bytes(&bits, sizeof bits);
  }
  void Text(const std::string& s) {
    Int(static_cast<long long>(s.size()));
    Bytes(s.data(), s.size());
  }
  void Program(const Tape& tape) {
    Int(static_cast<long long>(tape.code.size()));
    for (const Instruction& in : tape.code) {
      Int(static_cast<int>(in.op));
      Int(in.a);
      Int(in.b);
      Int(in.c);
      Int(in.index);
      Double(in.value);
      Int(in.first_choice);
      Int(in.choice_count);
    }
    for (int r : tape.choice_registers) Int(r);
    Int(-1);
    for (int r : tape.outputs) Int(r);
    Int(-2);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace

std::string DefinitionDigest(const CompiledModel& model) {
  Fnv1a h;
  const ModelSpec& s = model.spec;
  // Each state's own tolerance and the default run time change results too.
  for (const StateInfo& x : s.states) {
    h.Text(x.name);
    h.Double(x.atol);
  }
  h.Double(s.default_t_end);
  h.Int(-1);
  for (const ParameterInfo& p : s.parameters) h.Text(p.name);
  h.Int(-2);
  for (const ChoiceInfo& c : s.choices) {
    h.Text(c.name);
    for (const std::string& v : c.values) h.Text(v);
  }
  h.Int(-3);
  for (const SurfaceInfo& g : s.surfaces) {
    h.Int(static_cast<int>(g.kind));
    h.Int(g.direction);
    h.Int(g.filippov);
  }
  h.Int(-4);
  h.Int(static_cast<long long>(s.walls.size()));
  h.Int(s.phase_reference.surface);
  h.Int(s.phase_reference.direction);
  h.Int(s.phase_reference.liftoff_wall);
  h.Int(s.phase_reference.sliding_exit);
  h.Program(model.field);
  for (const auto* programs : {&model.surfaces, &model.walls, &model.resets}) {
    h.Int(static_cast<long long>(programs->size()));
    for (const Tape& t : *programs) h.Program(t);
  }
  h.Program(model.init);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h.value()));
  return text;
}

}  // namespace nsprc::model_file
