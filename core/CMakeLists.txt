# asaa_core: the robot's software. Links Eigen and the standard library only.
# It is the union of small libraries, one per folder (docs/ARCHITECTURE.md "Folders").

set(ASAA_CORE_ALLOWED_LINKS Eigen3::Eigen)

function(asaa_core_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC Eigen3::Eigen)
  asaa_target_defaults(${name})
endfunction()

# shared vocabulary: messages, parameters
asaa_core_library(asaa_core_base messages.cpp)

# one library per folder
include(${CMAKE_CURRENT_SOURCE_DIR}/perception/perception.cmake)  # time sync, lifting, Hungarian, tracker
include(${CMAKE_CURRENT_SOURCE_DIR}/gaze/gaze.cmake)              # SUD, gaze planners
include(${CMAKE_CURRENT_SOURCE_DIR}/map/map.cmake)                # local map, distance field
include(${CMAKE_CURRENT_SOURCE_DIR}/planning/planning.cmake)      # motion primitives, path planner
include(${CMAKE_CURRENT_SOURCE_DIR}/control/control.cmake)        # mixer, flight controller, servo
include(${CMAKE_CURRENT_SOURCE_DIR}/pipeline.cmake)               # the robot stack wired together

set(ASAA_CORE_LIBS asaa_core_pipeline asaa_core_perception asaa_core_gaze asaa_core_map
    asaa_core_planning asaa_core_control asaa_core_base)
add_library(asaa_core INTERFACE)
target_link_libraries(asaa_core INTERFACE ${ASAA_CORE_LIBS})

# write what asaa_core links, for the isolation test
set(core_links "")
foreach(lib ${ASAA_CORE_LIBS})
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
