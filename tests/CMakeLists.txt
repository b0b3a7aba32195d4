find_package(Catch2 2 REQUIRED)
include(Catch)
# core's tests: no MuJoCo, no task files (the shipped scenes' worlds come from tests/data/worlds).
add_executable(stylecost_core_tests
  core/cost_test.cc core/style_features_test.cc core/neural_cost_test.cc core/kinematics_test.cc
  core/gradient_test.cc core/collision_test.cc core/optimizer_test.cc core/process_test.cc
  core/interpolation_test.cc core/motion_context_test.cc)
get_property(_kkt GLOBAL PROPERTY STYLECOST_CONDENSED_KKT)
if(_kkt)
  target_sources(stylecost_core_tests PRIVATE core/kkt_solver_test.cc)
  set_source_files_properties(core/kkt_solver_test.cc tasks/planning_test.cc
    PROPERTIES COMPILE_DEFINITIONS STYLECOST_CONDENSED_KKT=1)
endif()
target_link_libraries(stylecost_core_tests PRIVATE stylecost_planning PkgConfig::IPOPT
  Catch2::Catch2WithMain)
target_include_directories(stylecost_core_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(stylecost_core_tests PRIVATE
  STYLECOST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
catch_discover_tests(stylecost_core_tests EXTRA_ARGS -w NoTests)

add_executable(stylecost_tests
  learn/preferences_test.cc learn/queries_test.cc learn/kinds_test.cc learn/raters_test.cc
  learn/trainer_test.cc learn/posterior_test.cc learn/query_selection_test.cc
  learn/registry_test.cc learn/toys/toy_cost_kind.cc learn/toys/toy_strategy.cc
  learn/kinds/trajectory_test.cc learn/styles_test.cc learn/train_config_test.cc learn/cost_kind_test.cc learn/label_log_test.cc
  learn/pretrain_test.cc
  learn/runner/experiment_config_test.cc learn/runner/experiment_test.cc
  learn/runner/job_pool_test.cc learn/runner/run_dir_test.cc
  learn/runner/sweep_test.cc learn/runner/study_stats_test.cc learn/runner/anova_test.cc learn/runner/simulated_crowd_test.cc learn/people/label_db_test.cc
  learn/people/human_study_test.cc learn/people/online_study_test.cc
  sim/mujoco_model_test.cc sim/executor_test.cc sim/render_test.cc sim/robots_test.cc sim/convex_test.cc
  tasks/task_test.cc tasks/planning_test.cc tools/cli_test.cc tools/bad_input_test.cc
  tools/robots_cli_test.cc tools/studio_test.cc
  test_binary.cc)
# The program's path goes into test_binary.cc alone (it is the one flag build/ and build-mumps/
# differ in, so ccache shares every other test file between them).
set_source_files_properties(test_binary.cc PROPERTIES
  COMPILE_DEFINITIONS "STYLECOST_BINARY=\"$<TARGET_FILE:stylecost>\"")
pkg_check_modules(TEST_SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
target_link_libraries(stylecost_tests PRIVATE stylecost_commands stylecost_studio mujoco::mujoco Catch2::Catch2WithMain
  PkgConfig::TEST_SQLITE3)
target_include_directories(stylecost_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(stylecost_tests PRIVATE
  STYLECOST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STYLECOST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(stylecost_tests stylecost)
# -w NoTests: a CTest entry whose name matches no test case fails instead of passing.
catch_discover_tests(stylecost_tests EXTRA_ARGS -w NoTests)

# The labeling and study pages in headless Chromium (Debian's chromium, chromium-driver and
# python3-selenium; tools/scripts/test.sh installs them). The study test uses the labeling test's run.
set(WEB_WORK "${CMAKE_CURRENT_BINARY_DIR}/web_runs")
foreach(t labeling study bad_requests)
  add_test(NAME web.${t} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/web_test.py
    --stylecost $<TARGET_FILE:stylecost> --work ${WEB_WORK} ${t})
  set_tests_properties(web.${t} PROPERTIES TIMEOUT 600)
endforeach()
set_tests_properties(web.labeling PROPERTIES FIXTURES_SETUP web_run)
set_tests_properties(web.study PROPERTIES FIXTURES_REQUIRED web_run)
# A crowd participant's flow (issue 28) on a copy of that run: tests/web/online_study_test.py.
add_test(NAME web.online COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/online_study_test.py
  --stylecost $<TARGET_FILE:stylecost> --work ${WEB_WORK})
set_tests_properties(web.online PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED web_run)
# The style studio (issue 27): a slider drag replans and the 3D view (three.js, software WebGL
# here) updates; bad requests; an export equals stylecost plan. Latencies in web_runs/studio.json.
add_test(NAME web.studio COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/studio_test.py
  --stylecost $<TARGET_FILE:stylecost> --work ${WEB_WORK} --report ${WEB_WORK}/studio.json)
set_tests_properties(web.studio PROPERTIES TIMEOUT 600)
# The shipped nginx config (tools/deploy/) in front of the study server with TLS on loopback:
# token-free participant pages, the refused dashboard, 60 participants at once with a kill and
# restart of the server mid-study (tests/web/proxy_test.py; figures in web_runs/proxy.json).
add_test(NAME web.proxy COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/proxy_test.py
  --stylecost $<TARGET_FILE:stylecost> --work ${WEB_WORK} --report ${WEB_WORK}/proxy.json)
set_tests_properties(web.proxy PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED web_run)

# The paper's ANOVA of Study 1 (learn/runner/anova.h) against statsmodels and scipy, on a
# simulated paper.yaml study (python3-statsmodels; tools/scripts/test.sh installs it).
add_test(NAME stats.anova_statsmodels COMMAND /usr/bin/python3
  ${CMAKE_CURRENT_SOURCE_DIR}/stats/anova_statsmodels_test.py --stylecost $<TARGET_FILE:stylecost>
  --work ${CMAKE_CURRENT_BINARY_DIR}/stats_runs)
set_tests_properties(stats.anova_statsmodels PROPERTIES TIMEOUT 600)

# Sweeps under a real one-node Slurm (tools/scripts/test.sh installs slurm-wlm and munge); skipped (77)
# where it cannot run as root. Also: a sweep killed mid-point finishes on the next run.
add_test(NAME sweep.slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/slurm_test.sh
  $<TARGET_FILE:stylecost> ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep)
set_tests_properties(sweep.slurm PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
add_test(NAME sweep.resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/resume_test.sh
  $<TARGET_FILE:stylecost> ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep)
set_tests_properties(sweep.resume PROPERTIES TIMEOUT 600)

# The Python module (tools/python): pytest from Debian's python3-pytest, on the module built in
# build/python; the CLI for the round trips. The GIL test times two threads against one, so it
# runs alone (RUN_SERIAL): another test on the second core would take the parallelism away.
set(PYTEST /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tools/python/tests)
set(PYTEST_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python;STYLECOST_BINARY=$<TARGET_FILE:stylecost>;PYTHONDONTWRITEBYTECODE=1")
add_test(NAME python.pytest COMMAND ${PYTEST} -k "not releases_the_gil")
add_test(NAME python.gil COMMAND ${PYTEST} -k "releases_the_gil")
set_tests_properties(python.pytest python.gil PROPERTIES TIMEOUT 900 ENVIRONMENT "${PYTEST_ENV}")
set_tests_properties(python.gil PROPERTIES RUN_SERIAL TRUE)

# Issue 29's reproducers (tests/data/repro2, from ../shared/repro/hardening2), one CTest each:
# tests/hardening/hardening2_test.py says what each asserts.
foreach(t names alias_bomb sweep_linear sweep_index fs_errors devices edited_files label_log
    concurrency lease slowloris messages)
  add_test(NAME hardening2.${t} COMMAND /usr/bin/python3
    ${CMAKE_CURRENT_SOURCE_DIR}/hardening/hardening2_test.py --stylecost $<TARGET_FILE:stylecost>
    --python-dir ${PROJECT_BINARY_DIR}/python ${t})
  # LABELS hardening: what they check does not depend on the planner's linear solver, so
  # .ci/run's second (MUMPS) suite leaves them out (-LE hardening).
  set_tests_properties(hardening2.${t} PROPERTIES TIMEOUT 600 LABELS hardening
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endforeach()
# Expansion time is compared between two sizes in one process: not beside another test's load.
set_tests_properties(hardening2.sweep_linear PROPERTIES RUN_SERIAL TRUE)

# A fresh clone has no CTest timing history, so `ctest -j` would start these long scripts in
# the order written and end with one of them alone on a core. COST (about their seconds on the
# 2-core machine) starts them first; the short Catch2 tests fill the other core.
foreach(t_cost web.labeling:60 sweep.resume:45 hardening2.concurrency:40 sweep.slurm:35
    python.pytest:30 web.studio:25 hardening2.edited_files:20 web.study:18 hardening2.slowloris:17
    hardening2.lease:10)
  string(REPLACE ":" ";" _tc ${t_cost})
  list(GET _tc 0 _t)
  list(GET _tc 1 _c)
  set_tests_properties(${_t} PROPERTIES COST ${_c})
endforeach()
