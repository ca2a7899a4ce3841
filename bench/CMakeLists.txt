# Google Benchmark programs (Release): element kernels; run with build/bench/bench_element.
add_executable(bench_element bench_element.cpp)
target_link_libraries(bench_element PRIVATE ancfdae::engine benchmark::benchmark ancfdae_warnings)
