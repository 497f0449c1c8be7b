// A network's monodromy swept chunk by chunk while its period is recorded (MonodromyStream) is
// the monodromy of the whole record, to the last bit: the chunks depend on the record only.

#include <gtest/gtest.h>

#include <stdexcept>

#include "models/sns_chain/sns_chain.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/orbit/monodromy.h"
#include "nsprc/prc/model_cycle.h"

namespace nsprc {
namespace {

class MonodromyStreamTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = ModelFromNetwork(CompileNetworkText(SnsChainNetworkText(2), "sns-chain")).release();
    cycle_ = new LimitCycle(FindModelCycle(*model_, {}));
  }
  static void TearDownTestSuite() {
    delete cycle_;
    delete model_;
  }
  static SimulationOptions Recorded() {
    SimulationOptions options;
    options.recording = Recording::kFull;
    return options;
  }

  static HybridModel* model_;
  static LimitCycle* cycle_;
};

HybridModel* MonodromyStreamTest::model_ = nullptr;
LimitCycle* MonodromyStreamTest::cycle_ = nullptr;

TEST_F(MonodromyStreamTest, SweptWhileRecordedEqualsTheWholeRecordsSweep) {
  ASSERT_TRUE(cycle_->ok()) << cycle_->message;
  ASSERT_TRUE(SweepsInChunks(*model_));
  for (const bool coarse : {true, false}) {
    MonodromyStream stream(*model_, coarse, /*keep_propagators=*/!coarse);
    const SimulationResult one = IntegrateOnePeriod(*model_, cycle_->x0, cycle_->discrete0,
                                                    3 * cycle_->period, Recorded(), &stream);
    ASSERT_TRUE(one.ok()) << one.message;
    // Several chunks: most were handed over during the integration.
    ASSERT_GT(one.trajectory.dense.num_pieces(), 3000);
    StepPropagators streamed_steps, whole_steps;
    const MonodromyResult streamed = stream.Finish(one.trajectory, &streamed_steps);
    const MonodromyResult whole =
        Monodromy(*model_, one.trajectory, coarse ? nullptr : &whole_steps, coarse);
    ASSERT_TRUE(streamed.ok()) << streamed.message;
    ASSERT_TRUE(whole.ok()) << whole.message;
    EXPECT_TRUE(streamed.matrix == whole.matrix) << coarse;
    EXPECT_TRUE(streamed.before_return == whole.before_return) << coarse;
    EXPECT_EQ(streamed.propagators_kept, !coarse);
    if (coarse) continue;
    ASSERT_EQ(streamed_steps.steps.size(), whole_steps.steps.size());
    const Vector z = Vector::LinSpaced(model_->num_states(), -1.0, 2.0);
    Vector a(z.size()), b(z.size());
    for (size_t s = 0; s < whole_steps.steps.size(); ++s) {
      ASSERT_EQ(streamed_steps.steps[s].segment, whole_steps.steps[s].segment) << s;
      ASSERT_EQ(streamed_steps.steps[s].first_piece, whole_steps.steps[s].first_piece) << s;
      ASSERT_EQ(streamed_steps.steps[s].end_piece, whole_steps.steps[s].end_piece) << s;
      streamed_steps.ApplyTransposed(s, z, a);
      whole_steps.ApplyTransposed(s, z, b);
      ASSERT_EQ(a, b) << s;
    }
  }
  // And the cycle's own monodromy (swept while its last iterate was recorded) is the record's.
  const MonodromyResult again = Monodromy(*model_, cycle_->trajectory);
  ASSERT_TRUE(again.ok()) << again.message;
  EXPECT_TRUE(again.matrix == cycle_->monodromy);
}

// A stream stopped midway (the integration failed or threw) sweeps no more and cannot finish;
// the record it read may go.
TEST_F(MonodromyStreamTest, AStoppedStreamLetsTheRecordGo) {
  ASSERT_TRUE(cycle_->ok()) << cycle_->message;
  MonodromyStream stream(*model_, /*coarse=*/false, /*keep_propagators=*/true);
  {
    const SimulationResult one = IntegrateOnePeriod(*model_, cycle_->x0, cycle_->discrete0,
                                                    3 * cycle_->period, Recorded(), &stream);
    ASSERT_TRUE(one.ok()) << one.message;
    stream.Stop();
  }
  EXPECT_THROW(stream.Finish(cycle_->trajectory), std::logic_error);
}

}  // namespace
}  // namespace nsprc
