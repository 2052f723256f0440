find_package(Catch2 2 REQUIRED)

include(Catch)

add_executable(dqlcs_tests
  main.cpp
  core/sim_time_test.cpp
  core/scheduler_test.cpp
  core/rng_test.cpp
  core/sensor_packet_test.cpp
  core/bba_test.cpp
  core/learner_test.cpp
  core/classifier_test.cpp
  core/qlcs_test.cpp
  core/task_test.cpp
  core/dqlcs_test.cpp
  core/external_test.cpp
  core/xcs_test.cpp
  core/xcs_benchmarks_test.cpp
  core/stats_test.cpp
  core/sharing_test.cpp
  core/experiment_test.cpp
  devices/geometry_test.cpp
  devices/sensors_test.cpp
  devices/b12_base_test.cpp
  devices/robot_world_test.cpp
  devices/arena_test.cpp
  devices/group_world_test.cpp
  devices/bus_test.cpp
  devices/radio_modem_test.cpp
  devices/serial_switch_test.cpp
  devices/base_link_test.cpp
  devices/command_computer_test.cpp
  devices/host_computer_test.cpp
  devices/link_faults_test.cpp
  devices/motion_test.cpp
  dsl/scenario_test.cpp
  tools/run_test.cpp
  tools/environment_test.cpp
  tools/group_test.cpp
  tools/thesis_scenarios_test.cpp
  tools/golden_test.cpp
  tools/timing_test.cpp
  tools/path_test.cpp
  tools/room_test.cpp
  tools/replay_test.cpp
  tools/dol_test.cpp
  tools/sweep_test.cpp
  tools/json_test.cpp
  tools/text_test.cpp
  tools/shard_test.cpp
  tools/report_test.cpp
  tools/checkpoint_test.cpp
  tools/aliasing_test.cpp
  tools/bba_test.cpp
  tools/xcs_test.cpp
  tools/xcs_benchmark_test.cpp
  tools/vector_environment_test.cpp
  tools/tune_test.cpp
  tools/experiment_test.cpp
  tools/discovery_test.cpp
  tools/pool_test.cpp
  tools/calibrate_test.cpp
  dsl/override_test.cpp
  dsl/modules_test.cpp
  dsl/include_test.cpp
  dsl/robots_test.cpp
  dsl/text_file_test.cpp
  dsl/experiment_file_test.cpp
  dsl/schema_test.cpp
)
target_link_libraries(dqlcs_tests PRIVATE dqlcs::app Catch2::Catch2 fmt::fmt dqlcs_warnings dqlcs_determinism dqlcs_codegen)
target_compile_definitions(dqlcs_tests PRIVATE DQLCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(dqlcs_tests)

# The command-line program, as a user runs it: exit codes, help, and error text.
# Shipped scenarios mutated key by key: each variant is refused with a located error or runs to a
# sane end. About 1.5 min, so labelled slow (the sanitize preset leaves it out).
add_test(NAME cli.mutated_scenarios_refused_or_sane
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/mutate-scenarios.py $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/mutate scenarios/thesis/approach_goal.toml scenarios/thesis/seek_goal_modular.toml
          scenarios/examples/walls_two_beacons.toml scenarios/examples/peer.toml
          scenarios/examples/gaff_three_robots.toml)
set_tests_properties(cli.mutated_scenarios_refused_or_sane PROPERTIES LABELS slow TIMEOUT 1200)

# Every input that ever failed the fuzzer is a scenario or a located error, never a crash.
add_test(NAME fuzz.regressions_stay_fixed
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/check-regressions.sh $<TARGET_FILE:dqlcs> ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions)

# Every bad input of the hardening issue: exit 2, located, nothing written, earlier outputs kept.
add_test(NAME cli.bad_inputs_refused
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/bad-inputs.py $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/bad-inputs)

# Output folders as a user names them (#31): every spelling works or is refused before the work,
# and no file of a user's in them is touched.
add_test(NAME cli.output_folders_keep_users_files
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/output-folders.py $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/output-folders)

# Names full of markup, and a path that is not UTF-8, stay text in every SVG and page (#31).
add_test(NAME cli.hostile_names_stay_text
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/hostile-names.py $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/hostile-names)

# A user's experiment file: every verdict recomputed from the long-form trials.csv with NumPy.
add_test(NAME report.experiment_verdicts_recompute
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/experiment-recompute.py $<TARGET_FILE:dqlcs>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/experiment-recompute)

# Every JSON file and stream dqlcs writes, for every shipped scenario, parses strictly (#33).
add_test(NAME json.every_output_parses_strictly
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/json-strict.py $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/json-strict)
# docs/results.md's generated blocks: tests/golden/results-small.md at three seeds, byte for byte.
add_test(NAME docs.results_blocks_regenerate
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/results-regenerate.py $<TARGET_FILE:dqlcs>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/results-regenerate)

# Chapter 6's verdicts: every quartile is NumPy's type-7 percentile of a seeds.csv column.
add_test(NAME report.verdict_quartiles_are_type_7
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/report-quartiles.py $<TARGET_FILE:dqlcs>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report-quartiles)

add_test(NAME cli.exit_codes_and_messages
  COMMAND ${CMAKE_COMMAND} -DDQLCS=$<TARGET_FILE:dqlcs> -DSRC=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli
          -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli_test.cmake)

# The golden files again, from a Debug build of the same sources: Debug and Release must agree
# byte for byte. Builds a second tree, so it is labelled slow.
add_test(NAME golden.debug_build_matches
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/check-debug-build.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/debug-check)
set_tests_properties(golden.debug_build_matches PROPERTIES LABELS slow TIMEOUT 1800)

# And from clang++ (Debian's clang, from tools/setup.sh): the whole tree, tests and benchmarks
# included, builds with both compilers under warnings-as-errors, and both give the same bytes.
add_test(NAME golden.clang_build_matches
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/check-debug-build.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/clang-check
          Release clang++ all)
set_tests_properties(golden.clang_build_matches PROPERTIES LABELS slow TIMEOUT 1800)

# The report page as a reader opens it: headless Chromium, offline (Debian's chromium, from tools/setup.sh).
add_test(NAME report.renders_offline_in_chromium
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/report-in-chromium.sh $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/report-chromium)
set_tests_properties(report.renders_offline_in_chromium PROPERTIES TIMEOUT 600)
# Every shipped scenario and reference example validates against `dqlcs schema`, which refuses
# bad keys, types, bounds and choices (python3-jsonschema, from tools/setup.sh).
add_test(NAME schema.shipped_scenarios_validate
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/schema-validates.py $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR})
# `dqlcs draw`'s room and `dqlcs replay`'s page as a reader sees them in headless Chromium, and the
# docs' copy of the room current.
add_test(NAME draw_and_replay.render_in_chromium
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/pictures-in-chromium.sh $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/pictures-chromium)
set_tests_properties(draw_and_replay.render_in_chromium PROPERTIES TIMEOUT 600)

# The code follows .clang-format (Debian 12's clang-format 14, from tools/setup.sh).
add_test(NAME format.clang_format_clean COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format-check.sh ${PROJECT_SOURCE_DIR})

# The outputs as a script reads them (Python's csv module, Debian's python3 from tools/setup.sh):
# bit strings keep their leading zeros, numbers are numbers.
add_test(NAME outputs.read_by_python_csv
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/read-outputs.py $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/read-outputs)

# Long runs resume exactly: a run killed with SIGKILL after a checkpoint, resumed, writes the
# files of an uninterrupted run byte for byte.
add_test(NAME run.resume_after_kill
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/resume-after-kill.sh $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR})
set_tests_properties(run.resume_after_kill PROPERTIES TIMEOUT 300)
add_test(NAME run.disk_full_leaves_the_previous_set
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/disk-full.sh $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR})
set_tests_properties(run.disk_full_leaves_the_previous_set PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
add_test(NAME sweep.shards_merge_to_one_sweep
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/shards.sh $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.shards_merge_to_one_sweep PROPERTIES TIMEOUT 600)
add_test(NAME sweep.slurm_cluster_recipe
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/slurm-cluster.sh $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.slurm_cluster_recipe PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS slow)

# The reference's examples, each put in place of its section in the reference's whole scenario,
# pass `dqlcs check` (Python 3.11's tomllib, from tools/setup.sh's python3).
add_test(NAME docs.reference_examples_check
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check-reference-snippets.py $<TARGET_FILE:dqlcs>
          ${PROJECT_SOURCE_DIR}/docs/scenario-reference.md ${CMAKE_CURRENT_BINARY_DIR}/reference-examples)

# The README's gnuplot line, run after a run as a reader would (Debian's gnuplot-nox, from tools/setup.sh).
add_test(NAME readme.gnuplot_line_plots_cycles
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/readme-gnuplot.sh $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR})

# Progress on an 80-column terminal (a pseudo-terminal): a 20,000-trial run and a 1000-seed
# sweep each leave one line.
add_test(NAME cli.progress_one_line_at_80_columns
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/progress-on-a-terminal.py $<TARGET_FILE:dqlcs> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/progress)

# The structure of the tree (#26, #52): each library includes only those below it (core < devices <
# dsl < tools), each folder of the application layer only the floors below it, no circle of
# includes, main a table of commands, no file of the libraries, tools/ or python/ over 800 lines.
add_test(NAME structure.floors_and_sizes
  COMMAND ${DQLCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check-structure.py ${PROJECT_SOURCE_DIR})

# The installed package (#26): cmake --install into a scratch prefix, docs/examples/cpp/ built
# against it with find_package(dqlcs), and its numbers the ones dqlcs run prints. It links the
# libraries as built, so the sanitize preset leaves it out (label installs).
add_test(NAME package.installed_example_builds_and_agrees
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/installed-package.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/installed-package ${CMAKE_CXX_COMPILER})
set_tests_properties(package.installed_example_builds_and_agrees PROPERTIES LABELS installs TIMEOUT 600)

# The Python package (python/): pytest on Debian's interpreter, the built package on PYTHONPATH,
# from the source folder; nothing written into the tree (no cache, no bytecode).
# The community's own conformance tests run against the real packages: Gymnasium and PettingZoo
# (not in Debian) from DQLCS_PYTHON_VENDOR, a folder beside the clone in CI
# (../shared/vendor/python); where it is missing, the tests that need them say so in one line
# each (pytest -rs) and check the rest.
set(DQLCS_PYTHON_VENDOR "${PROJECT_SOURCE_DIR}/../shared/vendor/python" CACHE PATH
  "Gymnasium and PettingZoo for the Python tests (a folder on PYTHONPATH); none there: those tests skip")
if(DQLCS_BUILD_PYTHON)
  set(python_path ${PROJECT_BINARY_DIR}/python)
  if(EXISTS ${DQLCS_PYTHON_VENDOR}/gymnasium)
    string(APPEND python_path ":${DQLCS_PYTHON_VENDOR}")
  else()
    message(STATUS "No Gymnasium at DQLCS_PYTHON_VENDOR (${DQLCS_PYTHON_VENDOR}): its conformance tests will skip")
  endif()
  add_test(NAME python.pytest
    COMMAND ${DQLCS_PYTHON} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${python_path};PYTHONDONTWRITEBYTECODE=1" LABELS python TIMEOUT 900)
endif()
