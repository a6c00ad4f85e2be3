# Micro-benchmarks (Google Benchmark) of the soft-sphere stages on a synthetic dense
# packing; whole-run speed on the chute is `granflow bench` (docs/performance.md).
find_package(benchmark REQUIRED)
add_executable(bench_soft_sphere bench_soft_sphere.cpp)
target_link_libraries(bench_soft_sphere PRIVATE granflow_lib benchmark::benchmark)
add_executable(bench_contact_dynamics bench_contact_dynamics.cpp)
target_link_libraries(bench_contact_dynamics PRIVATE granflow_lib benchmark::benchmark)
