# tools/python/python.cmake: asaa_python, gaze policies written in Python
# (path/to/file.py:Class) through an embedded interpreter (pybind11), built
# against Debian's /usr/bin/python3 and its numpy (tools/bootstrap)
set(PYTHON_EXECUTABLE /usr/bin/python3)
set(Python_EXECUTABLE /usr/bin/python3)
set(Python3_EXECUTABLE /usr/bin/python3)
find_package(pybind11 CONFIG REQUIRED)
add_library(asaa_python STATIC ${CMAKE_CURRENT_LIST_DIR}/python_policy.cpp)
target_include_directories(asaa_python PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_python PUBLIC asaa_scenarios PRIVATE pybind11::embed)
# pybind11's namespace is hidden: so are the classes that hold its objects
set_target_properties(asaa_python PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
asaa_target_defaults(asaa_python)
