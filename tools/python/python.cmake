# tools/python/python.cmake: asaa_python, gaze policies written in Python
# (path/to/file.py:Class) through an embedded interpreter (pybind11), built
# against Debian's /usr/bin/python3 and its numpy (tools/bootstrap)
set(PYTHON_EXECUTABLE /usr/bin/python3)
set(Python_EXECUTABLE /usr/bin/python3)
set(Python3_EXECUTABLE /usr/bin/python3)
find_package(pybind11 CONFIG REQUIRED)
add_library(asaa_python STATIC ${CMAKE_CURRENT_LIST_DIR}/python_policy.cpp ${CMAKE_CURRENT_LIST_DIR}/observation.cpp)
target_include_directories(asaa_python PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_python PUBLIC asaa_scenarios PRIVATE pybind11::embed)
# pybind11's namespace is hidden: so are the classes that hold its objects
set_target_properties(asaa_python PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
asaa_target_defaults(asaa_python)

# the package asaa (python/asaa: Episode, GazeEnv) with its extension module
# _asaa, in build/python/asaa: importable with PYTHONPATH=build/python. Not in
# the sanitizer build (an instrumented module needs an instrumented python)
if(NOT ASAA_SANITIZE)
  pybind11_add_module(asaa_pymodule MODULE ${CMAKE_CURRENT_LIST_DIR}/module.cpp ${CMAKE_CURRENT_LIST_DIR}/observation.cpp
                      ${CMAKE_CURRENT_LIST_DIR}/python_policy.cpp)
  set_target_properties(asaa_pymodule PROPERTIES OUTPUT_NAME _asaa
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/asaa)
  target_include_directories(asaa_pymodule PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(asaa_pymodule PRIVATE asaa_experiment asaa_scenarios)
  file(GLOB asaa_py_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/asaa/*.py)
  foreach(src IN LISTS asaa_py_sources)
    get_filename_component(name ${src} NAME)
    configure_file(${src} ${CMAKE_BINARY_DIR}/python/asaa/${name} COPYONLY)
  endforeach()
endif()
