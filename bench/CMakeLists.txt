# Google Benchmark programs (Release): element kernels, static solves, scaling with the model
# size and threads, and whole mechanisms (build/bench/bench_*).
add_executable(bench_element bench_element.cpp)
target_link_libraries(bench_element PRIVATE ancfdae::engine benchmark::benchmark ancfdae_warnings)
add_executable(bench_statics bench_statics.cpp)
target_link_libraries(bench_statics PRIVATE ancfdae::engine benchmark::benchmark ancfdae_warnings)
add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE ancfdae::engine benchmark::benchmark ancfdae_warnings)
add_executable(bench_mechanism bench_mechanism.cpp)
target_link_libraries(bench_mechanism PRIVATE ancfdae::engine benchmark::benchmark ancfdae_warnings)
target_compile_definitions(bench_mechanism PRIVATE ANCFDAE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
