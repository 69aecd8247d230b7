# The Python package gpcddp (pybind11): built into <build>/python/gpcddp, importable there with
# PYTHONPATH=<build>/python, installed into GPCDDP_PYTHON_INSTALL_DIR.
# NO_EXTRAS: no link-time optimization (its serial LTRANS warnings, a slower link, no gain here).
pybind11_add_module(gpcddp_python_uq MODULE NO_EXTRAS src/uq_module.cpp)
set_target_properties(gpcddp_python_uq PROPERTIES
  OUTPUT_NAME _uq
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/gpcddp)
target_link_libraries(gpcddp_python_uq PRIVATE gpcddp::uq gpcddp_warnings)

# The pure-Python files beside the extension, copied at build time (edits are picked up).
set(GPCDDP_PYTHON_SOURCES gpcddp/__init__.py gpcddp/uq.py)
foreach(file IN LISTS GPCDDP_PYTHON_SOURCES)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${file}
            ${CMAKE_BINARY_DIR}/python/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  list(APPEND GPCDDP_PYTHON_COPIES ${CMAKE_BINARY_DIR}/python/${file})
endforeach()
add_custom_target(gpcddp_python_files ALL DEPENDS ${GPCDDP_PYTHON_COPIES})
add_dependencies(gpcddp_python_uq gpcddp_python_files)

install(TARGETS gpcddp_python_uq LIBRARY DESTINATION ${GPCDDP_PYTHON_INSTALL_DIR}/gpcddp)
install(FILES ${GPCDDP_PYTHON_SOURCES} DESTINATION ${GPCDDP_PYTHON_INSTALL_DIR}/gpcddp)
