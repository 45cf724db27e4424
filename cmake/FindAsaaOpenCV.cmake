# Debian's OpenCV component packages (libopencv-core-dev, ...) ship headers and
# libraries but no CMake config (only the umbrella libopencv-dev does, and it
# pulls in GTK and Qt). Imported targets OpenCV::<component>, found by hand.
find_path(AsaaOpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(c ${AsaaOpenCV_FIND_COMPONENTS})
  find_library(AsaaOpenCV_${c}_LIBRARY NAMES opencv_${c} REQUIRED)
  if(NOT TARGET OpenCV::${c})
    add_library(OpenCV::${c} UNKNOWN IMPORTED)
    set_target_properties(OpenCV::${c} PROPERTIES
      IMPORTED_LOCATION ${AsaaOpenCV_${c}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${AsaaOpenCV_INCLUDE_DIR})
  endif()
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(AsaaOpenCV REQUIRED_VARS AsaaOpenCV_INCLUDE_DIR)
