# asaa_core: the robot's software. Links Eigen and the standard library only.
# It is the union of small libraries, one per half of the robot stack.

set(ASAA_CORE_ALLOWED_LINKS Eigen3::Eigen)

function(asaa_core_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC Eigen3::Eigen)
  asaa_target_defaults(${name})
endfunction()

# shared vocabulary: messages, parameters
asaa_core_library(asaa_core_base messages.cpp)

include(${CMAKE_CURRENT_SOURCE_DIR}/sense.cmake)     # SUD, gaze, time sync, lifting, tracker
include(${CMAKE_CURRENT_SOURCE_DIR}/map.cmake)       # local map, distance field
include(${CMAKE_CURRENT_SOURCE_DIR}/avoid.cmake)     # map, EDF, primitives, planner, controllers
include(${CMAKE_CURRENT_SOURCE_DIR}/pipeline.cmake)  # the robot stack wired together

add_library(asaa_core INTERFACE)
target_link_libraries(asaa_core INTERFACE asaa_core_pipeline asaa_core_avoid asaa_core_map asaa_core_sense asaa_core_base)

# write what asaa_core links, for the isolation test
set(core_links "")
foreach(lib asaa_core_base asaa_core_sense asaa_core_map asaa_core_avoid asaa_core_pipeline)
  if(TARGET ${lib})
    get_target_property(type ${lib} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(l ${lib} INTERFACE_LINK_LIBRARIES)
    else()
      get_target_property(l ${lib} LINK_LIBRARIES)
    endif()
    if(l)
      list(APPEND core_links ${l})
    endif()
  endif()
endforeach()
list(REMOVE_DUPLICATES core_links)
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/core_links.txt CONTENT "${core_links}")
