# HDF5 layer of the applications (not a numerical module: the libraries never depend on it).
add_library(gpcddp_h5io src/h5_writer.cpp src/h5_reader.cpp src/publish_file.cpp
            src/temporary_file.cpp src/signal_cleanup.cpp)
add_library(gpcddp::h5io ALIAS gpcddp_h5io)
target_include_directories(gpcddp_h5io PUBLIC include ${HDF5_INCLUDE_DIRS})
target_link_libraries(gpcddp_h5io PUBLIC Eigen3::Eigen ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES}
                      PRIVATE gpcddp_warnings)
target_compile_definitions(gpcddp_h5io PUBLIC ${HDF5_DEFINITIONS})
