add_executable(bench_uq bench_uq.cpp)
target_link_libraries(bench_uq PRIVATE gpcddp::uq benchmark::benchmark gpcddp_warnings)
add_executable(bench_ddp bench_ddp.cpp)
target_link_libraries(bench_ddp PRIVATE gpcddp::ddp benchmark::benchmark gpcddp_warnings)
