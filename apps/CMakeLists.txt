add_subdirectory(io)

add_library(gpcddp_app_common common/src/usage_error.cpp)
add_library(gpcddp::app_common ALIAS gpcddp_app_common)
target_include_directories(gpcddp_app_common PUBLIC common/include)
target_link_libraries(gpcddp_app_common PRIVATE gpcddp_warnings)

add_executable(uq_quadrature tools/uq_quadrature.cpp)
target_link_libraries(uq_quadrature PRIVATE gpcddp::uq gpcddp::h5io gpcddp::app_common
                      CLI11::CLI11 gpcddp_warnings)
install(TARGETS uq_quadrature RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(gpc_quadrature_study tools/gpc_quadrature_study.cpp)
target_link_libraries(gpc_quadrature_study PRIVATE gpcddp::ddp gpcddp::app_common CLI11::CLI11 gpcddp_warnings)
