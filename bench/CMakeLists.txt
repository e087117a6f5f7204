find_package(benchmark REQUIRED)

add_executable(sigel_bench_vm vm_bench.cc)
target_link_libraries(sigel_bench_vm PRIVATE sigel_bench_workload sigel_options benchmark::benchmark
                                             benchmark::benchmark_main)
