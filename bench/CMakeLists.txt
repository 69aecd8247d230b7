add_executable(bench_uq bench_uq.cpp)
target_link_libraries(bench_uq PRIVATE gpcddp::uq benchmark::benchmark gpcddp_warnings)
