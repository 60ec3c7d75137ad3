# Benchmarks of ssg::hand: see README.md. Not part of ctest.
add_executable(ssg_hand_bench hand_bench.cc)
target_link_libraries(ssg_hand_bench PRIVATE ssg::hand benchmark::benchmark)
target_compile_options(ssg_hand_bench PRIVATE -Wall -Wextra)
