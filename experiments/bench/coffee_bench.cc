// Speed of the coffee task (thesis section 2.4.2, issue: one pouring trial with geometric vision
// at least 5x real time). Run: build/bin/coffee_bench --benchmark_repetitions=5
//   BM_PouringTrial/<policy>: one trial of configs/table_2_2.yaml's cell `demos: 10` (policy 0:
//     the learned ProMP, MAP; 1: the teacher): the cameras' consensus on the machine's ball, the
//     adaptation (joint-space start and two Algorithm 3 conditionings) or the teacher's IK plan,
//     and the 500 Hz controlled MuJoCo run with the beans until the settle time ends. Learning
//     happens once, outside the timed loop (the runner's prepare). Counter real_time_factor =
//     simulated s / wall s.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "core/random.h"
#include "experiments/harness/harness.h"

namespace ttlab::experiments {
namespace {

std::unique_ptr<Experiment> pouringCell(const std::string& policy) {
  RunOptions options;
  options.config_path = std::string(TTLAB_BENCH_SOURCE_DIR) + "/configs/table_2_2.yaml";
  options.overrides = {"sweep={demos: [10]}", "params.policy=" + policy};
  const ResolvedConfig config = resolveConfig(options);
  return config.runner->factory(Params(config.cells.front().params, "params"));
}

void BM_PouringTrial(benchmark::State& state) {
  const std::unique_ptr<Experiment> cell = pouringCell(state.range(0) == 0 ? "promp" : "teacher");
  std::mt19937_64 prepare_rng = makeRng(29, {kPrepareStream});
  cell->prepare(prepare_rng);
  const std::vector<MetricSpec> metrics = cell->metrics();
  std::size_t simulated_column = 0;
  while (metrics[simulated_column].name != "simulated_s") ++simulated_column;
  double simulated_s = 0.0;
  std::int64_t trial = 0;
  for (auto _ : state) {
    std::mt19937_64 rng = makeRng(29, {static_cast<std::uint64_t>(trial)});
    const TrialRecord record = cell->runTrial(trial++, rng);
    simulated_s += record[simulated_column];
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PouringTrial)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace ttlab::experiments

BENCHMARK_MAIN();
