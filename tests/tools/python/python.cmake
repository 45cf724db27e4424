# tests/tools/python: Python gaze policies (tools/python) through the asaa
# binary, one CTest test per test_ method of python_policy_test.py (unittest,
# run by Debian's /usr/bin/python3: the interpreter the policies are embedded
# with), found by reading the file, so a new case is registered too
set(asaa_python_test ${CMAKE_CURRENT_LIST_DIR}/python_policy_test.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${asaa_python_test})
file(STRINGS ${asaa_python_test} asaa_python_cases REGEX "^    def test_[a-z0-9_]+\\(")
foreach(line IN LISTS asaa_python_cases)
  string(REGEX REPLACE "^    def test_([a-z0-9_]+)\\(.*" "\\1" case "${line}")
  add_test(NAME python_policy_${case}
    COMMAND /usr/bin/python3 ${asaa_python_test} $<TARGET_FILE:asaa> PythonPolicyTest.test_${case}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_policy_${case} PROPERTIES LABELS python)
endforeach()

# the package asaa (python/asaa): one CTest test per test_ method of
# package_test.py, where the module is built (not in the sanitizer build)
if(TARGET asaa_pymodule)
  set(asaa_package_test ${CMAKE_CURRENT_LIST_DIR}/package_test.py)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${asaa_package_test})
  file(STRINGS ${asaa_package_test} asaa_package_cases REGEX "^class [A-Za-z]+Test|^    def test_[a-z0-9_]+\\(")
  foreach(line IN LISTS asaa_package_cases)
    if(line MATCHES "^class ([A-Za-z]+Test)")
      set(suite ${CMAKE_MATCH_1})
      continue()
    endif()
    string(REGEX REPLACE "^    def test_([a-z0-9_]+)\\(.*" "\\1" case "${line}")
    add_test(NAME python_package_${case}
      COMMAND /usr/bin/python3 ${asaa_package_test} ${CMAKE_BINARY_DIR} ${suite}.test_${case}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_package_${case} PROPERTIES LABELS python)
  endforeach()
endif()
