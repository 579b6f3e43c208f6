# Benchmarks (Google Benchmark): speed goals are met here, never in timed unit tests.
find_package(benchmark REQUIRED)
