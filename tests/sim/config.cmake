# tests/sim/config.cmake: the strict YAML archive and the `asaa config` command.
asaa_test(config_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/config_test.cpp LIBS asaa_config)

# the command line path: exit code 2 plus the exact file:line:col message
set(ASAA_CONFIG_FIXTURES ${CMAKE_CURRENT_LIST_DIR}/../data/config)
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
  "error: --set objects\\[0\\]\\.radius=-1: objects\\[0\\]\\.radius: expected a number > 0, got \"-1\"")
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
