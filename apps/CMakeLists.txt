# The `krajina` program: one executable, subcommands. Only the viewer (view*.cpp) touches SDL2 and ImGui.
file(GLOB KRAJINA_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(krajina ${KRAJINA_APP_SOURCES})
target_link_libraries(krajina PRIVATE krajina_gl krajina_core CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                                      PkgConfig::STB SDL2::SDL2 PkgConfig::IMGUI Threads::Threads)
target_compile_definitions(krajina PRIVATE KRAJINA_VERSION="${PROJECT_VERSION}")
set_target_properties(krajina PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
krajina_warnings(krajina)

if(KRAJINA_BUILD_TESTS)
  # CLI tests run the real program, as a user would (apps/tests/cli_test.sh <krajina> <test name>).
  set(KRAJINA_CLI_TESTS render_default render_options info generate_roundtrip mesh_obj bad_input_exit_codes
                        bench_flight bench_lod bench_rings bench_bake bake settings_file view_headless_fallback sun sky_panorama
                        bench_sky help)
  foreach(t IN LISTS KRAJINA_CLI_TESTS)
    add_test(NAME CliTest.${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_test.sh $<TARGET_FILE:krajina> ${t})
    set_tests_properties(CliTest.${t} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE ENVIRONMENT "LP_NUM_THREADS=2")
  endforeach()
  add_test(NAME ViewerXvfbTest.frames30 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/viewer_test.sh $<TARGET_FILE:krajina>)
  set_tests_properties(ViewerXvfbTest.frames30 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE ENVIRONMENT "LP_NUM_THREADS=2")
endif()
