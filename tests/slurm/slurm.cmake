# tests/slurm: `asaa slurm` against a real one-node Slurm cluster on 127.0.0.1
# (slurm_test.sh starts and stops munged, slurmctld and slurmd itself), and its
# option checks without a cluster.

# nine short runs (tests/data/slurm/tiny.yaml) swept locally as the reference,
# then submitted twice: the cluster's 2 CPUs take the whole machine, hence RUN_SERIAL
add_test(NAME slurm_cluster_test
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/slurm_test.sh $<TARGET_FILE:asaa>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_cluster_test PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE LABELS slurm)

# --dry-run writes both scripts and submits nothing (no sbatch needed)
add_test(NAME slurm_dry_run
  COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf '${PROJECT_BINARY_DIR}/slurm-dry' && '$<TARGET_FILE:asaa>' slurm experiments/ci.yaml --out '${PROJECT_BINARY_DIR}/slurm-dry' --tasks 3 --cpus-per-task 2 --time 00:30:00 --partition batch --sbatch-arg=--account=lab --dry-run && test -x '${PROJECT_BINARY_DIR}/slurm-dry/slurm/asaa' && test -s '${PROJECT_BINARY_DIR}/slurm-dry/plan.csv' && echo dry-run-files-ok"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_dry_run PROPERTIES PASS_REGULAR_EXPRESSION
  "#SBATCH --array=1-3\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=2\n.*#SBATCH --partition=batch\n#SBATCH --time=00:30:00\n#SBATCH --account=lab\n.*sweep experiments/ci.yaml --shard \"\\$k/3\" --jobs 2.*--resume.*dry run, nothing submitted.*dry-run-files-ok")

# bad options: a clear error and exit 2 before anything is written
function(slurm_bad_input name expected)
  add_test(NAME slurm_bad_${name} COMMAND $<TARGET_FILE:asaa> slurm ${ARGN}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm_bad_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expected}")
endfunction()
slurm_bad_input(tasks_zero "--tasks: expected an integer in \\[1, 1000000\\], got \"0\""
  experiments/ci.yaml --out ${PROJECT_BINARY_DIR}/slurm-bad --tasks 0 --dry-run)
slurm_bad_input(tasks_too_many "--tasks: expected at most 12 \\(the runs of experiments/ci.yaml\\), got \"13\""
  experiments/ci.yaml --out ${PROJECT_BINARY_DIR}/slurm-bad --tasks 13 --dry-run)
slurm_bad_input(time_format "--time: expected HH:MM:SS[^\n]*got \"2h\""
  experiments/ci.yaml --out ${PROJECT_BINARY_DIR}/slurm-bad --time 2h --dry-run)
slurm_bad_input(time_minutes "--time: expected HH:MM:SS[^\n]*got \"01:75:00\""
  experiments/ci.yaml --out ${PROJECT_BINARY_DIR}/slurm-bad --time 01:75:00 --dry-run)
slurm_bad_input(cpus "--cpus-per-task: expected an integer in \\[1, 4096\\], got \"two\""
  experiments/ci.yaml --out ${PROJECT_BINARY_DIR}/slurm-bad --cpus-per-task two --dry-run)
slurm_bad_input(no_experiment "experiments/nonexistent.yaml"
  experiments/nonexistent.yaml --out ${PROJECT_BINARY_DIR}/slurm-bad --dry-run)
slurm_bad_input(no_out "--out: expected the sweep folder"
  experiments/ci.yaml --dry-run)
slurm_bad_input(status_not_slurm "not a Slurm sweep folder"
  status ${PROJECT_BINARY_DIR})
