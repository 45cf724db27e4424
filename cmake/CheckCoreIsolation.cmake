# core/ is robot software: it may include only Eigen, the standard library and
# its own headers. Used at configure time (FATAL_ERROR) and as a CTest test
# (cmake -DCORE_DIR=... -P CheckCoreIsolation.cmake).

set(ASAA_STD_HEADERS
  algorithm any array atomic bitset cassert cctype cerrno cfloat charconv chrono cinttypes
  climits cmath complex condition_variable cstddef cstdint cstdio cstdlib cstring ctime
  deque exception execution filesystem functional initializer_list iomanip ios iosfwd
  iostream istream iterator limits list locale map memory mutex new numeric optional
  ostream queue random ratio regex set shared_mutex sstream stack stdexcept streambuf
  string string_view system_error thread tuple type_traits typeinfo unordered_map
  unordered_set utility valarray variant vector)

function(asaa_check_core_isolation core_dir)
  file(GLOB_RECURSE files "${core_dir}/*.hpp" "${core_dir}/*.cpp" "${core_dir}/*.h" "${core_dir}/*.cc")
  set(violations "")
  foreach(f ${files})
    file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
    set(n 0)
    foreach(line ${lines})
      string(REGEX MATCH "[<\"]([^>\"]+)[>\"]" m "${line}")
      set(inc "${CMAKE_MATCH_1}")
      set(ok FALSE)
      if(inc MATCHES "^Eigen/" OR inc MATCHES "^unsupported/Eigen/" OR inc MATCHES "^core/")
        set(ok TRUE)
      else()
        list(FIND ASAA_STD_HEADERS "${inc}" idx)
        if(NOT idx EQUAL -1)
          set(ok TRUE)
        endif()
      endif()
      if(NOT ok)
        list(APPEND violations "${f}: #include <${inc}>")
      endif()
    endforeach()
  endforeach()
  if(violations)
    string(REPLACE ";" "\n  " msg "${violations}")
    message(FATAL_ERROR "core/ may include only Eigen, the C++ standard library and core/ headers:\n  ${msg}")
  endif()
endfunction()

if(CMAKE_SCRIPT_MODE_FILE AND CORE_DIR)
  asaa_check_core_isolation(${CORE_DIR})
  # link check: asaa_core's link interface, written at configure time
  if(CORE_LINKS_FILE AND EXISTS "${CORE_LINKS_FILE}")
    file(READ "${CORE_LINKS_FILE}" links)
    string(STRIP "${links}" links)
    foreach(l ${links})
      if(NOT l MATCHES "^(Eigen3::Eigen|asaa_core[a-z_]*)$")
        message(FATAL_ERROR "asaa_core links ${l}; core/ may link only Eigen and the standard library")
      endif()
    endforeach()
  endif()
endif()
