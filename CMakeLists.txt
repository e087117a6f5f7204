cmake_minimum_required(VERSION 3.25)
project(sigel VERSION 0.1.0 LANGUAGES C CXX)

# developer targets (tests, benchmarks) only when sigel is the top-level project
set(SIGEL_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(SIGEL_BUILD_TESTS "Build the GoogleTest suite" ${SIGEL_TOP_LEVEL})
option(SIGEL_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ${SIGEL_TOP_LEVEL})
option(SIGEL_WITH_MPI "Build the MPI evaluator (when MPI is found)" ON)
option(SIGEL_WARNINGS_AS_ERRORS "Treat compiler warnings in sigel's code as errors" ON)
option(SIGEL_FUZZ "Build the libFuzzer targets (clang; the sanitize preset)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(mujoco REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TBB REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)

find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
if(SIGEL_WITH_MPI)
  find_package(MPI COMPONENTS C)
endif()

# warnings and determinism flags for every target of ours
add_library(sigel_options INTERFACE)
target_compile_options(sigel_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Woverloaded-virtual
  # fused multiply-add would make results depend on the compiler's choices
  -ffp-contract=off
  $<$<BOOL:${SIGEL_WARNINGS_AS_ERRORS}>:-Werror>)

# --- common: errors, random streams -----------------------------------------
add_library(sigel_common
  src/common/error.cc
  src/common/rng.cc
  src/common/hash.cc
  src/common/text_file.cc
  src/common/version.cc)
target_include_directories(sigel_common PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sigel_common PRIVATE sigel_options fmt::fmt)
set_source_files_properties(src/common/version.cc PROPERTIES COMPILE_DEFINITIONS SIGEL_VERSION="${PROJECT_VERSION}")

# --- vm: the controller register machine (no physics) -----------------------
add_library(sigel_vm
  src/vm/opcode.cc
  src/vm/language.cc
  src/vm/controller_def.cc
  src/vm/decoded_program.cc
  src/vm/machine.cc
  src/vm/program_text.cc
  src/vm/program_binary.cc
  src/vm/effective_code.cc
  src/vm/program_generator.cc)
target_include_directories(sigel_vm PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(sigel_vm PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_vm PUBLIC sigel_common PRIVATE sigel_options fmt::fmt)

# --- sigel13: SIGEL 1.3's robots (.rrb, VRML meshes) read and assembled as MJCF ------
add_library(sigel_sigel13
  src/sigel13/tokenizer.cc
  src/sigel13/vrml_mesh.cc
  src/sigel13/rrb_robot.cc
  src/sigel13/rrb_mjcf.cc)
target_include_directories(sigel_sigel13 PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(sigel_sigel13 PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_sigel13 PUBLIC sigel_common PRIVATE sigel_options fmt::fmt tinyxml2::tinyxml2 mujoco::mujoco)

# --- sim: robots, MuJoCo episodes, fitness; model/ prepares any MJCF/URDF/.rrb model (private)
add_library(sigel_sim
  src/sim/mujoco_errors.cc
  src/sim/mujoco_ptr.cc
  src/model/model_check.cc
  src/model/model_preparation.cc
  src/sim/robot.cc
  src/sim/fitness.cc
  src/sim/episode.cc
  src/sim/trajectory.cc
  src/sim/orientation.cc
  src/sim/gait.cc)
target_include_directories(sigel_sim PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(sigel_sim PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_sim PUBLIC sigel_vm sigel_sigel13 mujoco::mujoco PRIVATE sigel_options fmt::fmt
                                                                           tinyxml2::tinyxml2 nlohmann_json::nlohmann_json)
target_compile_definitions(sigel_sim PRIVATE SIGEL_SOURCE_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots")

# --- render: MuJoCo's renderer off screen (EGL), video through ffmpeg --------------
add_library(sigel_render
  src/render/offscreen_context.cc
  src/render/camera_path.cc
  src/render/drawn_geoms.cc
  src/render/frame_renderer.cc
  src/render/video_writer.cc
  src/render/video_renderer.cc)
target_include_directories(sigel_render PUBLIC ${PROJECT_SOURCE_DIR}/include)
# MuJoCo finds OpenGL's functions through the EGL library loaded into the process
target_link_libraries(sigel_render PUBLIC sigel_sim PRIVATE sigel_options fmt::fmt OpenGL::EGL)

# --- eval: the evaluator interface, its threads and MPI backends, the cache, one evaluator shared
add_library(sigel_eval
  src/eval/episode_evaluation.cc
  src/eval/serial_evaluator.cc
  src/eval/thread_evaluator.cc
  src/eval/cached_evaluator.cc
  src/eval/shared_evaluator.cc)
target_include_directories(sigel_eval PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sigel_eval PUBLIC sigel_sim PRIVATE sigel_options TBB::tbb fmt::fmt)
# the MPI session and backend; without MPI a stub session (one process alone) stands in
if(SIGEL_WITH_MPI AND MPI_C_FOUND)
  target_sources(sigel_eval PRIVATE src/eval/mpi_session.cc src/eval/mpi_evaluator.cc)
  target_link_libraries(sigel_eval PUBLIC MPI::MPI_C)
  target_compile_definitions(sigel_eval PUBLIC SIGEL_HAVE_MPI=1 PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
else()
  target_sources(sigel_eval PRIVATE src/eval/mpi_session_stub.cc)
endif()

# --- evo: linear GP, tournaments, the dependency schedule -------------------------
add_library(sigel_evo
  src/evo/variation.cc
  src/evo/tournament.cc
  src/evo/evolution.cc)
target_include_directories(sigel_evo PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sigel_evo PUBLIC sigel_eval sigel_vm PRIVATE sigel_options fmt::fmt)

# --- store: the SQLite database of an output folder --------------------------------
add_library(sigel_store src/store/store.cc)
target_include_directories(sigel_store PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sigel_store PUBLIC sigel_evo SQLite::SQLite3 PRIVATE sigel_options fmt::fmt)

# --- config: experiment files ------------------------------------------------
add_library(sigel_config src/config/experiment.cc src/config/experiment_keys.cc src/config/toml_document.cc)
target_include_directories(sigel_config PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(sigel_config PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_config PUBLIC sigel_sim sigel_evo PRIVATE sigel_options fmt::fmt)

# --- experiment: the engine that runs, resumes, stops and queries experiments --------
add_library(sigel_experiment src/experiment/output_folder.cc src/experiment/run_set.cc src/experiment/experiment_check.cc)
target_include_directories(sigel_experiment PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sigel_experiment PUBLIC sigel_config sigel_store sigel_evo sigel_eval PRIVATE sigel_options fmt::fmt)

# --- stats: the statistical tests of sigel report -----------------------------------
add_library(sigel_stats src/stats/mann_whitney.cc)
target_include_directories(sigel_stats PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sigel_stats PRIVATE sigel_options)

# --- report: what runs reached, summarised (the /stats route, sigel report's page) -----
add_library(sigel_report src/report/fitness_summary.cc src/report/html_report.cc)
target_include_directories(sigel_report PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sigel_report PUBLIC sigel_store sigel_config PRIVATE sigel_stats sigel_options fmt::fmt)

# --- export: evolved programs as standalone C for real robots --------------------------
add_library(sigel_export src/export/c_controller.cc)
target_include_directories(sigel_export PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sigel_export PUBLIC sigel_vm PRIVATE sigel_sim sigel_common sigel_options fmt::fmt)

# --- server: the dashboard's HTTP server and JSON API (sigel serve) -----------------
add_library(sigel_server
  src/server/event_hub.cc
  src/server/served_experiment.cc
  src/server/catalog.cc
  src/server/scene_export.cc
  src/server/static_files.cc
  src/server/experiment_values.cc
  src/server/api.cc
  src/server/robot_checks.cc
  src/server/dashboard_server.cc)
target_include_directories(sigel_server PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_server PUBLIC sigel_experiment nlohmann_json::nlohmann_json
                                   PRIVATE sigel_report sigel_render sigel_options fmt::fmt PkgConfig::HTTPLIB)
# GCC 12 reports a false "may be used uninitialized" inside libstdc++'s <regex> at -O1 with the
# sanitizers (a GCC build with -fsanitize=address); the server's own code is still checked by
# every other warning
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(sigel_server PRIVATE -Wno-maybe-uninitialized)
endif()
# the front end's build output (target sigel_web), the default of sigel serve --web
set(SIGEL_WEB_DIR "${PROJECT_BINARY_DIR}/web" CACHE PATH "Folder of the built dashboard front end")

# --- bench workloads: shared by `sigel bench` and the Google Benchmark suite ----
add_library(sigel_bench_workload bench/vm_workload.cc bench/eval_workload.cc)
target_include_directories(sigel_bench_workload PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_bench_workload PUBLIC sigel_vm sigel_sim PRIVATE sigel_options)
# the scheduler simulator of `sigel bench schedule`: the real scheduler on a virtual clock
add_library(sigel_bench_schedule bench/virtual_clock.cc bench/recording_evaluator.cc)
target_include_directories(sigel_bench_schedule PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel_bench_schedule PUBLIC sigel_experiment PRIVATE sigel_options fmt::fmt)

# --- apps: the sigel command line --------------------------------------------
add_executable(sigel
  apps/sigel/main.cc
  apps/sigel/vm_commands.cc
  apps/sigel/sim_commands.cc
  apps/sigel/run_commands.cc
  apps/sigel/experiment_overrides.cc
  apps/sigel/progress_observer.cc
  apps/sigel/report_command.cc
  apps/sigel/bench_commands.cc
  apps/sigel/render_command.cc
  apps/sigel/subject.cc
  apps/sigel/serve_command.cc)
target_include_directories(sigel PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sigel PRIVATE sigel_vm sigel_sim sigel_eval sigel_evo sigel_store sigel_config sigel_experiment sigel_export sigel_stats sigel_report sigel_render nlohmann_json::nlohmann_json sigel_bench_workload sigel_bench_schedule sigel_options fmt::fmt CLI11::CLI11
                            sigel_server PkgConfig::HTTPLIB)
target_compile_definitions(sigel PRIVATE SIGEL_WEB_DIR="${SIGEL_WEB_DIR}")
# the command line's files as one translation unit: CLI11 (header only) is compiled once, not once
# per file (a unity build). So names in the files' anonymous namespaces must differ from file to
# file, and a source property such as COMPILE_DEFINITIONS would leave its file out
set_target_properties(sigel PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)

# --- web: the dashboard's front end (web/), bundled by esbuild into the build tree ----------
# `npm ci` installs web/package-lock.json's packages into the build tree (registry only at build
# time; nothing at run time); `sigel serve` serves SIGEL_WEB_DIR.
option(SIGEL_BUILD_WEB "Build the dashboard's front end (needs node and npm)" ON)
set(SIGEL_WEB_NODE_DIR "${CMAKE_BINARY_DIR}/web-npm")
if(SIGEL_BUILD_WEB)
  find_program(SIGEL_NODE node REQUIRED)
  find_program(SIGEL_NPM npm REQUIRED)
  file(GLOB SIGEL_WEB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/src/*)
  add_custom_command(
    OUTPUT ${SIGEL_WEB_NODE_DIR}/npm-ci.stamp
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SIGEL_WEB_NODE_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/web/package.json ${PROJECT_SOURCE_DIR}/web/package-lock.json ${SIGEL_WEB_NODE_DIR}/
    COMMAND ${SIGEL_NPM} ci --prefix ${SIGEL_WEB_NODE_DIR} --no-audit --no-fund --prefer-offline --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${SIGEL_WEB_NODE_DIR}/npm-ci.stamp
    DEPENDS ${PROJECT_SOURCE_DIR}/web/package.json ${PROJECT_SOURCE_DIR}/web/package-lock.json
    COMMENT "npm ci (the dashboard's packages)"
    VERBATIM)
  add_custom_command(
    OUTPUT ${SIGEL_WEB_DIR}/index.html ${SIGEL_WEB_DIR}/assets/main.js ${SIGEL_WEB_DIR}/assets/main.css
    COMMAND ${SIGEL_NODE} ${PROJECT_SOURCE_DIR}/web/build.mjs ${SIGEL_WEB_DIR} ${SIGEL_WEB_NODE_DIR}/node_modules
    DEPENDS ${SIGEL_WEB_NODE_DIR}/npm-ci.stamp ${PROJECT_SOURCE_DIR}/web/build.mjs ${SIGEL_WEB_SOURCES}
    COMMENT "esbuild: the dashboard -> ${SIGEL_WEB_DIR}"
    VERBATIM)
  add_custom_target(sigel_web ALL DEPENDS ${SIGEL_WEB_DIR}/index.html)
endif()

if(SIGEL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SIGEL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SIGEL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
