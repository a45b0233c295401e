# Google Benchmark programs: the bench_*.cpp files make one executable, scm_bench.
#   cmake --build build --target scm_bench && build/bench/scm_bench --benchmark_filter=BM_Step
# See bench/README.md for what each benchmark measures.
add_executable(scm_bench
  bench_footprint.cpp
  bench_centrality.cpp
  bench_contact.cpp
  bench_step.cpp
  bench_erosion.cpp
  bench_deposition.cpp
  bench_rig.cpp
  bench_terrain.cpp
  bench_host.cpp)
# OpenVDB directly: bench_terrain measures candidate tree layouts beside HeightField's.
target_link_libraries(scm_bench PRIVATE scm TBB::tbb OpenVDB::openvdb benchmark::benchmark benchmark::benchmark_main)
target_compile_options(scm_bench PRIVATE ${SCM_WARNINGS})
