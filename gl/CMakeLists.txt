# krajina_gl: the thin OpenGL 4.5 layer — RAII objects, context, pipeline state, embedded shaders, passes.
file(GLOB KRAJINA_SHADER_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*)
set(KRAJINA_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
string(JOIN "|" KRAJINA_SHADER_LIST ${KRAJINA_SHADER_FILES})
add_custom_command(
  OUTPUT ${KRAJINA_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${KRAJINA_EMBEDDED} -DFILES=${KRAJINA_SHADER_LIST}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  DEPENDS ${KRAJINA_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  COMMENT "Embedding shaders" VERBATIM)

file(GLOB KRAJINA_GL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(krajina_gl STATIC ${KRAJINA_GL_SOURCES} ${KRAJINA_EMBEDDED})
target_include_directories(krajina_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
target_link_libraries(krajina_gl PUBLIC krajina_core PkgConfig::EPOXY PRIVATE OpenGL::EGL fmt::fmt)
krajina_warnings(krajina_gl)

if(KRAJINA_BUILD_TESTS)
  file(GLOB KRAJINA_GL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(krajina_gl_tests ${KRAJINA_GL_TESTS})
  target_link_libraries(krajina_gl_tests PRIVATE krajina_gl GTest::gtest_main fmt::fmt PkgConfig::STB)
  # The uniform blocks and bindings shared with the shaders (shaders/uniform_blocks.h).
  target_include_directories(krajina_gl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
  target_compile_definitions(krajina_gl_tests PRIVATE KRAJINA_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests/goldens"
    KRAJINA_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/core/tests/data")
  krajina_warnings(krajina_gl_tests)
  # llvmpipe renders on the CPU: give each GL test room, and run them one at a time (they use both cores).
  gtest_discover_tests(krajina_gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
                       ENVIRONMENT "LP_NUM_THREADS=2")
endif()
