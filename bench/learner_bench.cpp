// One SAC gradient update (batch 256, 3 x 256 networks, a Fetch-sized problem), on one thread and
// with the batch's two halves on two threads; items/s = updates/s.
#include "goalbench/learner/sac.hpp"

#include <benchmark/benchmark.h>

namespace {

void BM_SacUpdate(benchmark::State& state) {
  const goalbench::learner::SacDimensions dims{25, 3, 4};
  goalbench::learner::SacOptions options;
  options.parallel_update = state.range(0) == 2;
  goalbench::learner::Sac agent(dims, options, 1);
  const int B = 256;
  const goalbench::learner::TransitionBatch batch = goalbench::learner::random_transition_batch(dims, B, 2);
  for (auto _ : state) benchmark::DoNotOptimize(agent.update(batch));
  state.SetItemsProcessed(state.iterations());
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * static_cast<double>(agent.update_macs_per_sample()) * B * 1e-9,
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SacUpdate)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
