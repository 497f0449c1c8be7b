// Each built-in model's file (models/<name>/<name>.toml, and the relay oscillator example's) is the
// compiled model: the same surfaces (found in the equations, matched up to order and sign), and
// the same field, Jacobians, surface and wall values and gradients to 1e-12 at random states on
// every side of every surface, for every choice; and the sns-hip iPRC from the file is the
// compiled one's.

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "models/registry.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc {
namespace {

std::string ModelPath(const std::string& relative) {
  return std::string(NSPRC_SOURCE_DIR) + "/" + relative;
}

struct Pair {
  std::unique_ptr<HybridModel> compiled;
  std::unique_ptr<HybridModel> file;
  std::vector<int> surface;  // compiled surface k is file surface surface[k] ...
  std::vector<int> sense;    // ... with g_file = sense[k] * g_compiled
};

double Relative(double a, double b) { return std::abs(a - b) / (1.0 + std::abs(b)); }

Vector RandomState(const HybridModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector x = model.InitialState();
  for (int i = 0; i < x.size(); ++i) x[i] += u(rng) * (5.0 + 2.0 * std::abs(x[i]));
  return x;
}

DiscreteState RandomSides(const HybridModel& model, std::mt19937& rng) {
  DiscreteState d = model.DiscreteAt(model.InitialState());
  for (auto& side : d.side) side = (rng() & 1) ? 1 : -1;
  return d;
}

// Matches each compiled surface with the file surface equal to it up to sign at random states.
void MatchSurfaces(Pair& p) {
  std::mt19937 rng(7);
  std::vector<Vector> states;
  for (int i = 0; i < 5; ++i) states.push_back(RandomState(*p.compiled, rng));
  const DiscreteState dc = p.compiled->DiscreteAt(states[0]);
  const DiscreteState df = p.file->DiscreteAt(states[0]);
  for (int k = 0; k < p.compiled->num_surfaces(); ++k) {
    int found = -1, sense = 0;
    for (int j = 0; j < p.file->num_surfaces() && found < 0; ++j) {
      for (int s : {+1, -1}) {
        bool same = true;
        for (const Vector& x : states) {
          same &= Relative(s * p.file->Surface(j, df, x.data()),
                           p.compiled->Surface(k, dc, x.data())) < 1e-12;
        }
        if (same) found = j, sense = s;
      }
    }
    ASSERT_GE(found, 0) << "compiled surface '" << p.compiled->spec().surfaces[k].name
                        << "' is not among the file's";
    EXPECT_EQ(p.file->spec().surfaces[found].kind, p.compiled->spec().surfaces[k].kind)
        << p.compiled->spec().surfaces[k].name;
    p.surface.push_back(found);
    p.sense.push_back(sense);
  }
  std::vector<int> sorted = p.surface;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end()) << "two surfaces match one";
  EXPECT_EQ(p.file->num_surfaces(), p.compiled->num_surfaces()) << "the file has extra surfaces";
}

Pair Load(const std::string& compiled_name, const std::string& file) {
  Pair p;
  p.compiled = MakeBuiltinModel(compiled_name);
  p.file = LoadModelFile(ModelPath(file));
  return p;
}

void ExpectNear(const double* a, const double* b, int size, const std::string& what) {
  for (int i = 0; i < size; ++i) {
    EXPECT_LT(Relative(a[i], b[i]), 1e-12) << what << " entry " << i << ": " << a[i] << " vs " << b[i];
  }
}

void ExpectSameEquations(Pair& p) {
  const ModelSpec& c = p.compiled->spec();
  const ModelSpec& f = p.file->spec();
  ASSERT_EQ(f.states.size(), c.states.size());
  for (size_t i = 0; i < c.states.size(); ++i) EXPECT_EQ(f.states[i].name, c.states[i].name);
  ASSERT_EQ(f.parameters.size(), c.parameters.size());
  for (size_t i = 0; i < c.parameters.size(); ++i) {
    EXPECT_EQ(f.parameters[i].name, c.parameters[i].name);
    EXPECT_EQ(f.parameters[i].value, c.parameters[i].value);
    EXPECT_EQ(f.parameters[i].domain, c.parameters[i].domain);
  }
  ASSERT_EQ(f.walls.size(), c.walls.size());
  EXPECT_EQ(f.phase_reference.liftoff_wall, c.phase_reference.liftoff_wall);
  for (int i = 0; i < p.compiled->num_states(); ++i) {
    EXPECT_NEAR(p.file->InitialState()[i], p.compiled->InitialState()[i], 1e-15);
  }
  MatchSurfaces(p);
  if (c.phase_reference.surface >= 0) {
    const int k = c.phase_reference.surface;
    EXPECT_EQ(f.phase_reference.surface, p.surface[k]);
    EXPECT_EQ(f.phase_reference.direction, p.sense[k] * c.phase_reference.direction);
  }
  const int n = p.compiled->num_states(), m = p.compiled->num_parameters();
  std::mt19937 rng(11);
  const int choices = c.choices.empty() ? 1 : static_cast<int>(c.choices[0].values.size());
  for (int choice = 0; choice < choices; ++choice) {
    if (!c.choices.empty()) {
      p.compiled->SetChoice(c.choices[0].name, c.choices[0].values[choice]);
      p.file->SetChoice(c.choices[0].name, c.choices[0].values[choice]);
    }
    for (int trial = 0; trial < 40; ++trial) {
      const Vector x = RandomState(*p.compiled, rng);
      const DiscreteState dc = RandomSides(*p.compiled, rng);
      DiscreteState df = p.file->DiscreteAt(x);
      for (size_t k = 0; k < p.surface.size(); ++k) {
        df.side[p.surface[k]] = static_cast<int8_t>(p.sense[k] * dc.side[k]);
      }
      Vector a(n), b(n);
      p.compiled->FreeField(dc, x.data(), a.data());
      p.file->FreeField(df, x.data(), b.data());
      ExpectNear(b.data(), a.data(), n, "field");
      Matrix ja(n, n), jb(n, n), pa(n, m), pb(n, m);
      p.compiled->FreeJacobian(dc, x.data(), ja.data());
      p.file->FreeJacobian(df, x.data(), jb.data());
      ExpectNear(jb.data(), ja.data(), n * n, "Jacobian");
      p.compiled->FreeParameterJacobian(dc, x.data(), pa.data());
      p.file->FreeParameterJacobian(df, x.data(), pb.data());
      ExpectNear(pb.data(), pa.data(), n * m, "parameter Jacobian");
      for (size_t k = 0; k < p.surface.size(); ++k) {
        const int j = p.surface[k];
        const double s = p.sense[k];
        EXPECT_LT(Relative(s * p.file->Surface(j, df, x.data()), p.compiled->Surface(k, dc, x.data())),
                  1e-12);
        Vector ga(n), gb(n), qa(m), qb(m);
        p.compiled->SurfaceGradient(k, dc, x.data(), ga.data());
        p.file->SurfaceGradient(j, df, x.data(), gb.data());
        gb *= s;
        ExpectNear(gb.data(), ga.data(), n, "surface gradient " + c.surfaces[k].name);
        p.compiled->SurfaceParameterGradient(k, dc, x.data(), qa.data());
        p.file->SurfaceParameterGradient(j, df, x.data(), qb.data());
        qb *= s;
        ExpectNear(qb.data(), qa.data(), m, "surface parameter gradient " + c.surfaces[k].name);
      }
      for (int w = 0; w < p.compiled->num_walls(); ++w) {
        EXPECT_LT(Relative(p.file->Wall(w, df, x.data()), p.compiled->Wall(w, dc, x.data())), 1e-12);
        Vector ga(n), gb(n), qa(m), qb(m);
        p.compiled->WallGradient(w, dc, x.data(), ga.data());
        p.file->WallGradient(w, df, x.data(), gb.data());
        ExpectNear(gb.data(), ga.data(), n, "wall gradient");
        p.compiled->WallParameterGradient(w, dc, x.data(), qa.data());
        p.file->WallParameterGradient(w, df, x.data(), qb.data());
        ExpectNear(qb.data(), qa.data(), m, "wall parameter gradient");
      }
    }
  }
}

TEST(ModelFileEquivalence, SnsHip) {
  Pair p = Load("sns-hip", "models/sns_hip/sns_hip.toml");
  ExpectSameEquations(p);
}

TEST(ModelFileEquivalence, StuartLandau) {
  Pair p = Load("stuart-landau", "models/stuart_landau/stuart_landau.toml");
  ExpectSameEquations(p);
}

TEST(ModelFileEquivalence, SquareWalls) {
  Pair p = Load("square-walls", "models/square_walls/square_walls.toml");
  ExpectSameEquations(p);
}

// The sns-hip iPRC from its file is the compiled model's to 1e-9 (relative to max |z|), sample
// by sample: the same steps, events and sweeps.
TEST(ModelFileEquivalence, SnsHipIprc) {
  const auto compiled = MakeBuiltinModel("sns-hip");
  const auto file = LoadModelFile(ModelPath("models/sns_hip/sns_hip.toml"));
  const LimitCycle cc = FindLimitCycle(*compiled, compiled->InitialState());
  const LimitCycle cf = FindLimitCycle(*file, file->InitialState());
  ASSERT_TRUE(cc.ok()) << cc.message;
  ASSERT_TRUE(cf.ok()) << cf.message;
  EXPECT_NEAR(cf.period, cc.period, 1e-9 * cc.period);
  const Iprc zc = ComputeIprc(*compiled, cc);
  const Iprc zf = ComputeIprc(*file, cf);
  ASSERT_TRUE(zc.ok()) << zc.message;
  ASSERT_TRUE(zf.ok()) << zf.message;
  ASSERT_EQ(zf.samples.size(), zc.samples.size());
  double largest = 0.0, error = 0.0;
  for (size_t i = 0; i < zc.samples.size(); ++i) {
    EXPECT_NEAR(zf.samples[i].t, zc.samples[i].t, 1e-9 * cc.period);
    largest = std::max(largest, zc.samples[i].z.cwiseAbs().maxCoeff());
    error = std::max(error, (zf.samples[i].z - zc.samples[i].z).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(error, 1e-9 * largest);
}

}  // namespace
}  // namespace nsprc
