# Sharding on real engines (issue 11): each command with --shard K/N runs whole and as 3 shards, once
# through GNU parallel and once as a job array of scripts/slurm/uwbsim-shards.sbatch on a private
# single-node Slurm cluster; `uwbsim merge` of the shards must equal the whole run byte for byte.
#
# uwb_add_shard_tests(<name> <command> <args>...): registers <name>_parallel_shards and
# <name>_slurm_shards for `uwbsim <command> <args>... --out DIR --shard K/N`. One line per command.
function(uwb_add_shard_tests name)
  add_test(NAME ${name}_parallel_shards
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/parallel_shards_test.sh" "$<TARGET_FILE:uwbsim>" ${ARGN})
  add_test(NAME ${name}_slurm_shards
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/slurm_shards_test.sh" "$<TARGET_FILE:uwbsim>"
                   "${UWB_SOURCE_DIR}/scripts/slurm/uwbsim-shards.sbatch" ${ARGN})
  set_tests_properties(${name}_parallel_shards ${name}_slurm_shards PROPERTIES
                       WORKING_DIRECTORY "${UWB_SOURCE_DIR}" SKIP_RETURN_CODE 77 TIMEOUT 300
                       ENVIRONMENT "UWB_SOURCE_DIR=${UWB_SOURCE_DIR}")
  # One private Slurm cluster at a time (each is its own ports and folders, but one host's CPUs).
  set_tests_properties(${name}_slurm_shards PROPERTIES RESOURCE_LOCK uwb_slurm_cluster)
endfunction()

uwb_add_shard_tests(dataset dataset --quiet --recipe "${CMAKE_CURRENT_SOURCE_DIR}/small_recipe.yaml")
uwb_add_shard_tests(experiment experiment --quiet --profile tiny
                    --config "${CMAKE_CURRENT_SOURCE_DIR}/small_experiment.yaml")
# report.md ends in its "## Cost" section of wall times; everything before it must be the same bytes.
set_tests_properties(experiment_parallel_shards experiment_slurm_shards PROPERTIES
                     ENVIRONMENT "UWB_SOURCE_DIR=${UWB_SOURCE_DIR};UWB_SHARD_TIMED=report.md:##_Cost")
uwb_add_shard_tests(layout_check layout-check --quiet --scene office --anchors default --method nwls
                    --seeds 3 --duration 10 --max-mean-m 5)
uwb_add_shard_tests(stress stress --quiet --scene office --vary packet_loss=0:0.5:3 --methods nwls,robust
                    --seeds 2 --duration 10)
