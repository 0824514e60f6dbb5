# Benchmarks (Google Benchmark) live here.
