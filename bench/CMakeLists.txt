# Benchmarks: see bench/README.md (the pub/sub benchmark lands with its sources).
