# Google Benchmark programs (Release): element kernels and static solves (build/bench/bench_*).
add_executable(bench_element bench_element.cpp)
target_link_libraries(bench_element PRIVATE ancfdae::engine benchmark::benchmark ancfdae_warnings)
add_executable(bench_statics bench_statics.cpp)
target_link_libraries(bench_statics PRIVATE ancfdae::engine benchmark::benchmark ancfdae_warnings)
