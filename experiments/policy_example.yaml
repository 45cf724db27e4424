# A gaze policy of your own against asaa and yaw_velocity (README "Your own
# gaze policy"): examples/policies/look_behind.py on the servo, the street
# over 5 seeds, 15 runs (3.5 minutes with --jobs 2 on this project's 2-core
# machine while it also built). `tools/asaa sweep experiments/policy_example.yaml`
# then `tools/asaa report results/policy_example`.
name: policy_example
description: "A Python gaze policy (look_behind) against asaa and yaw_velocity on the street"
scenarios:
  - file: scenarios/street.yaml
    seeds: [1, 2, 3, 4, 5]
paradigms:
  - asaa
  - yaw_velocity
  - {name: look_behind, policy: examples/policies/look_behind.py:LookBehind, actuator: servo}
jobs: 2
