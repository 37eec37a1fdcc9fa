// Parsing request bodies (api::parse_json): linear in the body, also for many small objects
// (with nlohmann's parser callback a 1 MiB body of "{}" took 70 s: quadratic).
#include <benchmark/benchmark.h>

#include <string>

#include "api/json_input.hpp"

static void ParseManySmallObjects(benchmark::State& state) {
  std::string body = "[";
  for (int i = 0; i < state.range(0); ++i) body += i ? ",{}" : "{}";
  body += "]";
  for (auto _ : state) benchmark::DoNotOptimize(scole::api::parse_json(body));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(ParseManySmallObjects)->Arg(10000)->Arg(40000)->Arg(160000)->Complexity()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
