# tests/sim/config.cmake: the strict YAML archive and the `asaa config` command.
asaa_test(config_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/config_test.cpp LIBS asaa_config)

# the command line path: exit code 2 plus the exact file:line:col message
set(ASAA_CONFIG_FIXTURES ${CMAKE_CURRENT_LIST_DIR}/../../data/config)
add_test(NAME cli_version COMMAND $<TARGET_FILE:asaa> --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "^asaa [^\n]+")
add_test(NAME cli_config_check_bad
  COMMAND $<TARGET_FILE:asaa> config check ${ASAA_CONFIG_FIXTURES}/bad_world.yaml --kind world)
set_tests_properties(cli_config_check_bad PROPERTIES PASS_REGULAR_EXPRESSION
  "error: [^\n]*bad_world\\.yaml:11:20: pedestrian_groups\\[1\\]\\.speed_max_mps: expected a number in \\[0, 5\\], got \"fast\"")
add_test(NAME cli_config_check_typo
  COMMAND $<TARGET_FILE:asaa> config check ${ASAA_CONFIG_FIXTURES}/typo_world.yaml --kind world)
set_tests_properties(cli_config_check_typo PROPERTIES PASS_REGULAR_EXPRESSION
  "typo_world\\.yaml:6:1: density_scal: unknown key \\(did you mean \"density_scale\"\\?\\)")
add_test(NAME cli_config_check_good
  COMMAND $<TARGET_FILE:asaa> config check ${ASAA_CONFIG_FIXTURES}/good_world.yaml --kind world)
set_tests_properties(cli_config_check_good PROPERTIES PASS_REGULAR_EXPRESSION "good_world\\.yaml: ok \\(world\\)")
add_test(NAME cli_config_check_set_bad
  COMMAND $<TARGET_FILE:asaa> config check ${ASAA_CONFIG_FIXTURES}/good_world.yaml --kind world
          --set objects[0].radius=-1)
set_tests_properties(cli_config_check_set_bad PROPERTIES PASS_REGULAR_EXPRESSION
  "error: --set objects\\[0\\]\\.radius=-1: objects\\[0\\]\\.radius: expected a number in \\(0, 1000\\], got \"-1\"")
# a world override from `run` keeps its world. prefix in the message
add_test(NAME cli_run_set_world_prefix
  COMMAND $<TARGET_FILE:asaa> run scenarios/street.yaml --duration 0.1 --quiet --set world.objects[0].radius=-1
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_run_set_world_prefix PROPERTIES PASS_REGULAR_EXPRESSION
  "error: --set world\\.objects\\[0\\]\\.radius=-1: objects\\[0\\]\\.radius: expected a number in \\(0, 1000\\], got \"-1\"")
# an oversize world is refused from its size at once (a 50 MB world took 66 s and 6.3 GB)
add_test(NAME cli_config_check_oversize
  COMMAND sh -c "f=\"$TMPDIR/oversize_world.yaml\"; truncate -s 52428800 \"$f\"; '$<TARGET_FILE:asaa>' config check --kind world \"$f\"; s=$?; rm -f \"$f\"; exit $s")
set_tests_properties(cli_config_check_oversize PROPERTIES PASS_REGULAR_EXPRESSION
  "oversize_world\\.yaml: too large for a configuration file \\(52428800 bytes; the limit is 2097152\\)")
add_test(NAME cli_config_dump
  COMMAND $<TARGET_FILE:asaa> config dump ${ASAA_CONFIG_FIXTURES}/good_world.yaml --kind world
          --set density_scale=2.5)
set_tests_properties(cli_config_dump PROPERTIES PASS_REGULAR_EXPRESSION "density_scale: 2\\.5")
add_test(NAME cli_config_unknown_kind
  COMMAND $<TARGET_FILE:asaa> config check ${ASAA_CONFIG_FIXTURES}/good_world.yaml)
set_tests_properties(cli_config_unknown_kind PROPERTIES PASS_REGULAR_EXPRESSION "cannot infer the config kind")
# the exit codes themselves: 2 on bad input and on bad usage
add_test(NAME cli_config_exit_code
  COMMAND sh -c [["$0" config check "$1" --kind world; test $? -eq 2]]
          $<TARGET_FILE:asaa> ${ASAA_CONFIG_FIXTURES}/bad_world.yaml)
add_test(NAME cli_usage_exit_code
  COMMAND sh -c [["$0" config check --no-such-option; test $? -eq 2]] $<TARGET_FILE:asaa>)
add_test(NAME cli_config_check_inferred_kind
  COMMAND $<TARGET_FILE:asaa> config check ${ASAA_CONFIG_FIXTURES}/worlds/tiny.yaml)
set_tests_properties(cli_config_check_inferred_kind PROPERTIES PASS_REGULAR_EXPRESSION "tiny\\.yaml: ok \\(world\\)")
# a scenario run from another folder: the missing world is named with where it was looked for
add_test(NAME cli_run_world_not_found
  COMMAND sh -c [["$0" run "$1" --duration 0.1 --quiet 2>&1; echo "exit=$?"]]
          $<TARGET_FILE:asaa> ${PROJECT_SOURCE_DIR}/scenarios/street.yaml
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(cli_run_world_not_found PROPERTIES PASS_REGULAR_EXPRESSION
  "street\\.yaml:4:8: world: cannot open file \"worlds/street\\.yaml\" \\(a relative path is taken from the working directory, [^\n]*\\).*exit=2")
# cross-field checks, declared once per pair (Archive::Order): at the key, with file:line:col
add_test(NAME cli_config_check_inverted_box
  COMMAND $<TARGET_FILE:asaa> config check ${ASAA_CONFIG_FIXTURES}/inverted_world.yaml --kind world)
set_tests_properties(cli_config_check_inverted_box PROPERTIES PASS_REGULAR_EXPRESSION
  "error: [^\n]*inverted_world\\.yaml:9:36: pedestrian_groups\\[0\\]\\.spawn\\.max: expected at least min \\(\\[-5\\.0, 2\\.0\\]\\), got \\[-4\\.0, -2\\.0\\]")
add_test(NAME cli_config_check_near_far
  COMMAND $<TARGET_FILE:asaa> config check scenarios/street.yaml --set camera.near_m=5 --set camera.far_m=2
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_config_check_near_far PROPERTIES PASS_REGULAR_EXPRESSION
  "error: --set camera.far_m=2: camera.far_m: expected above near_m \\(5.0\\), got 2.0")
add_test(NAME cli_config_check_servo_limits
  COMMAND $<TARGET_FILE:asaa> config check scenarios/street.yaml --set servo.angle_min_rad=4
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_config_check_servo_limits PROPERTIES PASS_REGULAR_EXPRESSION
  "servo.angle_min_rad: expected below angle_max_rad \\(3.92[0-9]*\\), got 4.0")
add_test(NAME cli_config_check_depth_range
  COMMAND $<TARGET_FILE:asaa> config check scenarios/street.yaml --set stereo.min_depth_m=20
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_config_check_depth_range PROPERTIES PASS_REGULAR_EXPRESSION
  "stereo.min_depth_m: expected below max_depth_m \\(10.0\\), got 20.0")
