# examples/policies/policies.cmake: the C++ example gaze policies, compiled
# into the asaa executable (an object library, so that their static
# registration, ASAA_REGISTER_GAZE_POLICY, is linked in). The Python examples
# beside them need no build.
add_library(asaa_example_policies OBJECT ${CMAKE_CURRENT_LIST_DIR}/look_behind.cpp)
target_include_directories(asaa_example_policies PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_example_policies PRIVATE asaa_core)
asaa_target_defaults(asaa_example_policies)
target_link_libraries(asaa PRIVATE asaa_example_policies)
