# The `krajina` program: one executable, subcommands. Only the viewer (cmd_view.cpp, viewer_*.cpp) touches SDL2
# and ImGui.
# The viewer's controller and key table: plain data over krajina_core, so krajina_viewer_tests runs them with no
# SDL, ImGui or GL.
set(KRAJINA_VIEWER_LOGIC_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer_controller.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer_keys.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer_lod_library.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer_render_scale.cpp)
add_library(krajina_viewer_logic STATIC ${KRAJINA_VIEWER_LOGIC_SOURCES})
target_include_directories(krajina_viewer_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(krajina_viewer_logic PUBLIC krajina_core)
krajina_warnings(krajina_viewer_logic)

file(GLOB KRAJINA_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM KRAJINA_APP_SOURCES ${KRAJINA_VIEWER_LOGIC_SOURCES})
add_executable(krajina ${KRAJINA_APP_SOURCES})
target_link_libraries(krajina PRIVATE krajina_viewer_logic krajina_gl krajina_core CLI11::CLI11 fmt::fmt
                                      nlohmann_json::nlohmann_json PkgConfig::STB SDL2::SDL2 PkgConfig::IMGUI
                                      Threads::Threads)
target_compile_definitions(krajina PRIVATE KRAJINA_VERSION="${PROJECT_VERSION}")
# `krajina lab` runs scripts/lab/report.py from the source tree and records its commit.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/cmd_lab.cpp PROPERTIES COMPILE_DEFINITIONS
                            KRAJINA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(krajina PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
krajina_warnings(krajina)

if(KRAJINA_BUILD_TESTS)
  # CLI tests run the real program, as a user would (apps/tests/cli_test.sh <krajina> <test name>).
  set(KRAJINA_CLI_TESTS render_default render_options info generate_roundtrip mesh_obj bad_input_exit_codes
                        bench_flight bench_lod bench_roam bench_rings bench_bake bake settings_file view_headless_fallback sun sky_panorama
                        bench_sky help scene_sun_spa scene_options scene_bad_input splat_map lod_error_within_tau lab_quick
                        lab_bad_input infinite tiles nodata)
  # A sanitizer build (the asan-ubsan preset) runs the programs several times slower: its CLI tests get
  # three times the time (CliTest.infinite took 5.6 min there at load 7).
  set(KRAJINA_CLI_TIMEOUT 300)
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    set(KRAJINA_CLI_TIMEOUT 900)
  endif()
  foreach(t IN LISTS KRAJINA_CLI_TESTS)
    add_test(NAME CliTest.${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_test.sh $<TARGET_FILE:krajina> ${t})
    set_tests_properties(CliTest.${t} PROPERTIES TIMEOUT ${KRAJINA_CLI_TIMEOUT} RUN_SERIAL TRUE
                                                 ENVIRONMENT "LP_NUM_THREADS=2")
  endforeach()
  add_test(NAME ViewerXvfbTest.frames30 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/viewer_test.sh $<TARGET_FILE:krajina>)
  set_tests_properties(ViewerXvfbTest.frames30 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE ENVIRONMENT "LP_NUM_THREADS=2")
  # README's "Viewer controls" table is exactly `krajina view --keys` (the key table, viewer_keys.h).
  add_test(NAME ViewerReadmeTest.controls COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/viewer_test.sh
                                              $<TARGET_FILE:krajina> keys ${PROJECT_SOURCE_DIR}/README.md)
  set_tests_properties(ViewerReadmeTest.controls PROPERTIES TIMEOUT 60)

  # The viewer's controller on the CPU (no display, no GL).
  file(GLOB KRAJINA_VIEWER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/viewer_*_test.cpp)
  add_executable(krajina_viewer_tests ${KRAJINA_VIEWER_TESTS})
  target_link_libraries(krajina_viewer_tests PRIVATE krajina_viewer_logic GTest::gtest_main)
  krajina_warnings(krajina_viewer_tests)
  gtest_discover_tests(krajina_viewer_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
endif()
