find_package(GTest REQUIRED)
include(GoogleTest)

# ctest LABELS say what each test exercises, so that a pass can choose (docs/development.md):
#   unit        the GoogleTest suites: sigel's code in process, what the sanitizers watch
#   cli         the real `sigel` binary driven by a script (so sanitized in the sanitize pass)
#   exported-c  exported C controllers compiled by gcc and run as processes of their own
#   render      MuJoCo's renderer through EGL (Mesa's llvmpipe) and ffmpeg
#   browser     the dashboard in headless chromium
#   slow        the longest (kill and resume, faults, MPI, the dashboard under load): -LE slow
#               leaves them out of a quick pass
# The sanitize pass leaves out exported-c, render and browser: their time goes to code outside
# the instrumented build (gcc's C, llvmpipe, chromium); the release pass runs them.

# the suites ThreadSanitizer runs (scripts/tsan: the threads backend, the evaluation cache, runs
# side by side, the engine, the pinned digests, episodes), also built alone as sigel_tsan_tests
set(SIGEL_TSAN_TEST_SOURCES
  sim/episode_test.cc
  eval/thread_evaluator_test.cc
  eval/cached_evaluator_test.cc
  eval/shared_evaluator_test.cc
  evo/tournament_play_test.cc
  evo/golden_digest_test.cc
  evo/evolution_test.cc
  experiment/output_folder_test.cc
  experiment/run_set_test.cc
)
set(SIGEL_TEST_LIBRARIES sigel_vm sigel_sim sigel_eval sigel_evo sigel_store sigel_config sigel_experiment sigel_export
                         sigel_stats sigel_report sigel_bench_schedule sigel_options fmt::fmt GTest::gtest
                         GTest::gtest_main)
set(SIGEL_TEST_DEFINITIONS SIGEL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data" SIGEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(sigel_tests
  ${SIGEL_TSAN_TEST_SOURCES}
  common/rng_test.cc
  common/enum_table_test.cc
  common/header_hygiene_test.cc
  common/text_file_test.cc
  vm/machine_test.cc
  vm/program_text_test.cc
  vm/program_binary_test.cc
  vm/effective_code_test.cc
  vm/program_generator_test.cc
  vm/controller_def_test.cc
  vm/machine_fuzz_test.cc
  vm/compat_test.cc
  sim/robot_test.cc
  model/model_check_test.cc
  sim/fitness_test.cc
  sim/shared_models_test.cc
  sim/mujoco_errors_test.cc
  sim/physics_stress_test.cc
  sigel13/vrml_mesh_test.cc
  sigel13/rrb_robot_test.cc
  sigel13/tokenizer_test.cc
  sigel13/rrb_mjcf_test.cc
  sim/gait_test.cc
  config/experiment_test.cc
  config/experiment_keys_test.cc
  config/toml_document_test.cc
  evo/variation_test.cc
  evo/tournament_test.cc
  store/store_test.cc
  export/c_controller_test.cc
  stats/mann_whitney_test.cc
  report/fitness_summary_test.cc
  bench/virtual_clock_test.cc
  bench/recording_evaluator_test.cc)
target_include_directories(sigel_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_tests PRIVATE ${SIGEL_TEST_LIBRARIES})
target_compile_definitions(sigel_tests PRIVATE ${SIGEL_TEST_DEFINITIONS})
# the exported controllers compiled and run by gcc are exported-c, the rest unit (with
# ExportedControllerFile: the ARM build and the names run the exporter in process)
gtest_discover_tests(sigel_tests TEST_FILTER "-*/ExportedController.*" DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 LABELS unit)
gtest_discover_tests(sigel_tests TEST_FILTER "*/ExportedController.*" DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 LABELS exported-c COST 30)

# only the suites TSan runs, so that the tsan build compiles 8 test files, not all; not in ctest
# (the same tests run from sigel_tests); scripts/tsan builds and runs it
add_executable(sigel_tsan_tests EXCLUDE_FROM_ALL ${SIGEL_TSAN_TEST_SOURCES})
target_include_directories(sigel_tsan_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_tsan_tests PRIVATE ${SIGEL_TEST_LIBRARIES})
target_compile_definitions(sigel_tsan_tests PRIVATE ${SIGEL_TEST_DEFINITIONS})

# the dashboard server: its own binary, linked with httplib, and it runs the sigel CLI for digests
add_executable(sigel_server_tests
  server/server_headers_test.cc
  server/event_hub_test.cc
  server/static_files_test.cc
  server/scene_export_test.cc
  server/api_test.cc
  server/dashboard_server_test.cc)
target_include_directories(sigel_server_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_server_tests PRIVATE sigel_server sigel_options fmt::fmt PkgConfig::HTTPLIB GTest::gtest
                                                 GTest::gtest_main)
target_compile_definitions(sigel_server_tests PRIVATE SIGEL_CLI="$<TARGET_FILE:sigel>" SIGEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sigel_server_tests sigel)
gtest_discover_tests(sigel_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)

# its own binary: it replaces the global operator new to count allocations
add_executable(sigel_alloc_tests sim/episode_alloc_test.cc)
target_include_directories(sigel_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_alloc_tests PRIVATE sigel_sim sigel_options GTest::gtest GTest::gtest_main)
target_compile_definitions(sigel_alloc_tests PRIVATE SIGEL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(sigel_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# the renderer: MuJoCo off screen through EGL (llvmpipe), video through ffmpeg
add_executable(sigel_render_tests
  render/camera_path_test.cc
  render/drawn_geoms_test.cc
  render/frame_renderer_test.cc
  render/video_writer_test.cc
  render/video_renderer_test.cc)
target_include_directories(sigel_render_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_render_tests PRIVATE sigel_render sigel_sim sigel_options fmt::fmt GTest::gtest GTest::gtest_main)
target_compile_definitions(sigel_render_tests PRIVATE SIGEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SIGEL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# the camera's path, the video writer (frames piped to ffmpeg) and the drawn geoms are sigel's code in
# process: unit;
# the frames drawn by llvmpipe: render
gtest_discover_tests(sigel_render_tests TEST_FILTER "CameraPath.*:VideoWriter.*:DrawnGeoms.*" DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS unit)
gtest_discover_tests(sigel_render_tests TEST_FILTER "-CameraPath.*:VideoWriter.*:DrawnGeoms.*" DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS render)

add_test(NAME sigel_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/sigel_cli_test.sh $<TARGET_FILE:sigel>
                                     ${PROJECT_SOURCE_DIR})
# the command line's overrides at the key table's limits
add_test(NAME sigel_key_limits COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/key_limits_test.sh $<TARGET_FILE:sigel>)
set_tests_properties(sigel_cli sigel_key_limits PROPERTIES LABELS cli)

# real models from ../shared/models; skipped (77) where that folder is absent
add_test(NAME sigel_shared_models COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/shared_models_test.sh
                                         $<TARGET_FILE:sigel> ${PROJECT_SOURCE_DIR})
set_tests_properties(sigel_shared_models PROPERTIES SKIP_RETURN_CODE 77 LABELS cli)

add_test(NAME sigel_sigel13 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/sigel13_test.sh $<TARGET_FILE:sigel>
                                    ${PROJECT_SOURCE_DIR})
set_tests_properties(sigel_sigel13 PROPERTIES SKIP_RETURN_CODE 77 LABELS cli)

add_test(NAME sigel_bad_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/bad_input_test.sh $<TARGET_FILE:sigel>
                                         ${PROJECT_SOURCE_DIR})
set_tests_properties(sigel_bad_inputs PROPERTIES LABELS cli)
# sigel render end to end (its mesh-model part needs ../shared/models and says so where absent)
add_test(NAME sigel_render COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/render_test.sh $<TARGET_FILE:sigel>
                                   ${PROJECT_SOURCE_DIR})
set_tests_properties(sigel_render PROPERTIES TIMEOUT 600 LABELS "cli;render")
add_test(NAME sigel_serve COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/serve_test.sh $<TARGET_FILE:sigel>)
# the dashboard under load (loopback): 64 event streams and 1,000 mixed valid and hostile requests
# during a run, every one answered as its kind expects, the run's digest that of an unloaded run
add_test(NAME sigel_dashboard_load COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/load-dashboard
                                           --sigel $<TARGET_FILE:sigel> --requests 1000)
set_tests_properties(sigel_dashboard_load PROPERTIES TIMEOUT 600 LABELS "cli;slow")
set_tests_properties(sigel_serve PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS cli)

add_test(NAME sigel_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/resume_test.sh $<TARGET_FILE:sigel>)
# kills at chosen write statements (SIGEL_FAULT_AT_STATEMENT), not after a sleep: the same on a
# loaded machine, so it need not run alone
set_tests_properties(sigel_resume PROPERTIES TIMEOUT 600 LABELS "cli;slow")

add_test(NAME sigel_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/fault_test.sh $<TARGET_FILE:sigel>)
set_tests_properties(sigel_faults PROPERTIES TIMEOUT 900 LABELS "cli;slow")

if(SIGEL_WITH_MPI AND MPI_C_FOUND)
  add_test(NAME sigel_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/mpi_test.sh $<TARGET_FILE:sigel>)
  set_tests_properties(sigel_mpi PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE LABELS "cli;slow")
endif()

# the dashboard in a real headless browser (Debian's chromium, playwright-core from npm), against
# the real `sigel serve` and CLI; screenshots in test-artifacts/web/
if(SIGEL_BUILD_WEB)
  add_test(NAME sigel_web
           COMMAND ${CMAKE_COMMAND} -E env SIGEL_BIN=$<TARGET_FILE:sigel> SIGEL_WEB_NODE_MODULES=${SIGEL_WEB_NODE_DIR}/node_modules
                   SIGEL_WEB_ARTIFACTS=${CMAKE_BINARY_DIR}/test-artifacts/web
                   ${SIGEL_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/web/dashboard.test.mjs)
  set_tests_properties(sigel_web PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS browser)
  # the front end's JavaScript held to its ESLint and Prettier configuration (web/lint.mjs, as
  # `npm run lint`), with the packages `npm ci` put into the build tree; skipped where they are not
  add_test(NAME sigel_web_lint COMMAND ${SIGEL_NODE} ${PROJECT_SOURCE_DIR}/web/lint.mjs ${SIGEL_WEB_NODE_DIR}/node_modules
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
  set_tests_properties(sigel_web_lint PROPERTIES LABELS lint SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# a store on read-only media read by every reader, a writer refused there, a full disk at creation
add_test(NAME sigel_readonly_store COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/readonly_store_test.sh
                                           $<TARGET_FILE:sigel>)
set_tests_properties(sigel_readonly_store PROPERTIES LABELS cli)

# 20 SIGKILLs resumed on threads and MPI, a full disk, a read-only folder (the disk parts need root)
add_test(NAME sigel_soak COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/soak_test.sh $<TARGET_FILE:sigel>)
# like sigel_resume, killed at chosen write statements: it need not run alone
set_tests_properties(sigel_soak PROPERTIES TIMEOUT 900 LABELS "cli;slow")

# longest first, so that the cores do not end on one long test alone: ctest starts the tests in
# order of the times it measured before (Testing/Temporary), or of COST in a new build folder
set_tests_properties(sigel_dashboard_load PROPERTIES COST 400)
set_tests_properties(sigel_soak PROPERTIES COST 300)
set_tests_properties(sigel_faults PROPERTIES COST 100)
set_tests_properties(sigel_render PROPERTIES COST 90)
set_tests_properties(sigel_resume PROPERTIES COST 60)
set_tests_properties(sigel_bad_inputs sigel_cli PROPERTIES COST 30)
