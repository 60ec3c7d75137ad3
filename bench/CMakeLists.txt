# Benchmarks: see bench/README.md. Not part of ctest: run them with `make bench`
# (or bench/run.sh <build_dir>).
add_executable(ssg_pubsub_bench
  pubsub_bench.cc
  bench_peers.cc
  bench_payload.cc)
target_link_libraries(ssg_pubsub_bench PRIVATE ssg::framework ssg::msgs benchmark::benchmark)
target_compile_options(ssg_pubsub_bench PRIVATE -Wall -Wextra)
add_subdirectory(perception)
add_subdirectory(hand)
add_subdirectory(arm)
add_subdirectory(sim)
