// Benchmarks of the core: one sampled controller update, whole paper runs, estimator cost vs time.
#include <benchmark/benchmark.h>
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
}
