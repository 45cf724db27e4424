# core/ is robot software: it may include only Eigen, the standard library,
# the compiler's SSE2 intrinsics and its own headers. Used at configure time (FATAL_ERROR) and as a CTest test
# (cmake -DCORE_DIR=... -P CheckCoreIsolation.cmake). With -DSIM_DIR=...:
# sim/ includes nothing from scenarios/ or tools/, and from core/ only its
# top-level headers. With -DTOOLS_DIR=...: the arrows inside tools/, cli ->
# report -> experiment and bench -> experiment, nothing back.

set(ASAA_STD_HEADERS
  algorithm any array atomic bitset cassert cctype cerrno cfloat charconv chrono cinttypes
  climits cmath complex condition_variable cstddef cstdint cstdio cstdlib cstring ctime
  deque exception execution filesystem functional initializer_list iomanip ios iosfwd
  iostream istream iterator limits list locale map memory mutex new numeric optional
  ostream queue random ratio regex set shared_mutex sstream stack stdexcept streambuf
  string string_view system_error thread tuple type_traits typeinfo unordered_map
  unordered_set utility valarray variant vector)
# the compiler's own intrinsics (no library; Eigen includes them too): SSE/SSE2
# (x86-64's baseline), always behind #if defined(__SSE2__) with a plain
# fallback, and immintrin.h for code compiled for AVX2 by a target attribute,
# picked at run time from the CPU, with a plain fallback giving the same numbers
set(ASAA_COMPILER_HEADERS xmmintrin.h emmintrin.h immintrin.h)

# Every "file: #include <header>" under dir whose header `allowed` (a
# function of the header name that sets ok) refuses, in out_var.
function(asaa_include_violations dir allowed out_var)
  file(GLOB_RECURSE files "${dir}/*.hpp" "${dir}/*.cpp" "${dir}/*.h" "${dir}/*.cc")
  set(violations "")
  foreach(f ${files})
    file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line ${lines})
      string(REGEX MATCH "[<\"]([^>\"]+)[>\"]" m "${line}")
      set(inc "${CMAKE_MATCH_1}")
      cmake_language(CALL ${allowed} "${inc}")
      if(NOT ok)
        list(APPEND violations "${f}: #include <${inc}>")
      endif()
    endforeach()
  endforeach()
  set(${out_var} "${violations}" PARENT_SCOPE)
endfunction()

function(asaa_core_include_ok inc)
  set(ok FALSE PARENT_SCOPE)
  if(inc MATCHES "^Eigen/" OR inc MATCHES "^unsupported/Eigen/" OR inc MATCHES "^core/")
    set(ok TRUE PARENT_SCOPE)
  else()
    list(FIND ASAA_STD_HEADERS "${inc}" idx)
    list(FIND ASAA_COMPILER_HEADERS "${inc}" idx_c)
    if(NOT idx EQUAL -1 OR NOT idx_c EQUAL -1)
      set(ok TRUE PARENT_SCOPE)
    endif()
  endif()
endfunction()

# sim/ is the simulated world and its meters: nothing from scenarios/ (the
# tasks that use it) or tools/ (the command line), the arrows of docs/ARCHITECTURE.md "Layers";
# from core/ only the top-level headers (messages, units, parameters, the
# pipeline's public interface), never a module inside a core/ folder
# an include is fine unless it matches ASAA_FORBIDDEN (a regex set by the caller)
function(asaa_forbidden_include_ok inc)
  if(inc MATCHES "${ASAA_FORBIDDEN}")
    set(ok FALSE PARENT_SCOPE)
  else()
    set(ok TRUE PARENT_SCOPE)
  endif()
endfunction()
set(ASAA_SIM_FORBIDDEN "^(scenarios|tools)/|^core/[^/]+/")

# tools/: the command line (cli/) sits on the report (report/) and the bench
# (bench/), both on the batch-experiment machinery (experiment/); nothing
# points back: experiment/ includes neither report/, bench/ nor cli/, report/
# neither bench/ nor cli/, bench/ neither report/ nor cli/
set(ASAA_TOOLS_experiment_FORBIDDEN "^tools/(report|bench|cli)/")
set(ASAA_TOOLS_report_FORBIDDEN "^tools/(bench|cli)/")
set(ASAA_TOOLS_bench_FORBIDDEN "^tools/(report|cli)/")

function(asaa_check_core_isolation core_dir)
  asaa_include_violations(${core_dir} asaa_core_include_ok violations)
  if(violations)
    string(REPLACE ";" "\n  " msg "${violations}")
    message(FATAL_ERROR "core/ may include only Eigen, the C++ standard library and core/ headers:\n  ${msg}")
  endif()
endfunction()

if(CMAKE_SCRIPT_MODE_FILE AND SIM_DIR)
  set(ASAA_FORBIDDEN "${ASAA_SIM_FORBIDDEN}")
  asaa_include_violations(${SIM_DIR} asaa_forbidden_include_ok violations)
  if(violations)
    string(REPLACE ";" "\n  " msg "${violations}")
    message(FATAL_ERROR "sim/ may not include scenarios/, tools/ or a module inside a core/ folder (only core/*.hpp):\n  ${msg}")
  endif()
endif()

if(CMAKE_SCRIPT_MODE_FILE AND TOOLS_DIR)
  set(all "")
  foreach(part experiment report bench)
    if(NOT IS_DIRECTORY "${TOOLS_DIR}/${part}")
      message(FATAL_ERROR "${TOOLS_DIR}/${part}: no such folder")
    endif()
    set(ASAA_FORBIDDEN "${ASAA_TOOLS_${part}_FORBIDDEN}")
    asaa_include_violations(${TOOLS_DIR}/${part} asaa_forbidden_include_ok violations)
    list(APPEND all ${violations})
  endforeach()
  if(all)
    string(REPLACE ";" "\n  " msg "${all}")
    message(FATAL_ERROR "tools/ points cli -> report -> experiment and bench -> experiment, never back:\n  ${msg}")
  endif()
endif()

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
