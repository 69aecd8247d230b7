# A tiny downstream project: proves that an installed gpcddp is usable with find_package.
cmake_minimum_required(VERSION 3.25)
project(gpcddp_consumer LANGUAGES CXX)
find_package(gpcddp REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gpcddp::uq)
# The gPC MPC example of docs/library.md.
add_executable(gpc_mpc_example gpc_mpc_example.cpp)
target_link_libraries(gpc_mpc_example PRIVATE gpcddp::gpc)
