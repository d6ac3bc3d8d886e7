# krajina_core: the algorithms. Links nothing graphical (no GL, SDL or ImGui) — KRAJINA_CORE_ONLY builds it and
# its tests on a machine without those packages.
file(GLOB_RECURSE KRAJINA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(krajina_core STATIC ${KRAJINA_CORE_SOURCES})
target_include_directories(krajina_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(krajina_core PUBLIC glm::glm PRIVATE fmt::fmt tomlplusplus::tomlplusplus PkgConfig::STB PkgConfig::SPNG
                                                          ZLIB::ZLIB Threads::Threads)
target_compile_definitions(krajina_core PUBLIC GLM_FORCE_XYZW_ONLY GLM_FORCE_DEPTH_ZERO_TO_ONE)
if(KRAJINA_WITH_GDAL)
  target_link_libraries(krajina_core PRIVATE GDAL::GDAL)
  target_compile_definitions(krajina_core PUBLIC KRAJINA_HAVE_GDAL=1)
endif()
krajina_warnings(krajina_core)

# Fuzzing (scripts/fuzz.sh): one harness per heightmap format and one for the settings parser. With clang they
# link libFuzzer, and krajina_core is instrumented for coverage; with another compiler they get
# fuzz_replay_main.cpp, which replays a corpus once. ctest replays the seed corpora scripts/fuzz.sh made.
if(KRAJINA_FUZZ)
  set(KRAJINA_FUZZ_LIBFUZZER OFF)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(KRAJINA_FUZZ_LIBFUZZER ON)
    target_compile_options(krajina_core PRIVATE -fsanitize=fuzzer-no-link,address,undefined -g)
    target_link_options(krajina_core PUBLIC -fsanitize=address,undefined)
  endif()
  set(KRAJINA_FUZZ_TARGETS png terrain-rgb terrarium raw hgt)
  if(KRAJINA_WITH_GDAL)
    list(APPEND KRAJINA_FUZZ_TARGETS gdal)
  endif()
  foreach(format IN LISTS KRAJINA_FUZZ_TARGETS ITEMS settings)
    if(format STREQUAL "settings")
      set(source fuzz/fuzz_settings.cpp)
    else()
      set(source fuzz/fuzz_heightmap.cpp)
    endif()
    set(target krajina_fuzz_${format})
    if(KRAJINA_FUZZ_LIBFUZZER)
      add_executable(${target} ${source})
      target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined -g)
      target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    else()
      add_executable(${target} ${source} fuzz/fuzz_replay_main.cpp)
    endif()
    target_compile_definitions(${target} PRIVATE KRAJINA_FUZZ_FORMAT="${format}")
    target_link_libraries(${target} PRIVATE krajina_core)
  endforeach()
endif()

if(KRAJINA_BUILD_TESTS)
  file(GLOB KRAJINA_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(krajina_core_tests ${KRAJINA_CORE_TESTS})
  target_link_libraries(krajina_core_tests PRIVATE krajina_core GTest::gtest_main fmt::fmt ZLIB::ZLIB)
  # Private helpers with rules of their own are tested directly (materials/splat_texels.h).
  target_include_directories(krajina_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(krajina_core_tests PRIVATE
    KRAJINA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
  if(KRAJINA_WITH_GDAL)
    target_link_libraries(krajina_core_tests PRIVATE GDAL::GDAL)  # the GDAL loader tests write GeoTIFFs
  endif()
  krajina_warnings(krajina_core_tests)
  gtest_discover_tests(krajina_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endif()

if(KRAJINA_BUILD_BENCHMARKS)
  file(GLOB KRAJINA_CORE_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(KRAJINA_CORE_BENCHES)
    add_executable(krajina_core_benchmarks ${KRAJINA_CORE_BENCHES})
    target_link_libraries(krajina_core_benchmarks PRIVATE krajina_core benchmark::benchmark_main)
    # The materials' rows name their kernel (materials/splat_kernels.h), like the tests.
    target_include_directories(krajina_core_benchmarks PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_compile_definitions(krajina_core_benchmarks PRIVATE
      KRAJINA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
    krajina_warnings(krajina_core_benchmarks)
  endif()
endif()
