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

if(KRAJINA_BUILD_TESTS)
  file(GLOB KRAJINA_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(krajina_core_tests ${KRAJINA_CORE_TESTS})
  target_link_libraries(krajina_core_tests PRIVATE krajina_core GTest::gtest_main fmt::fmt ZLIB::ZLIB)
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
    krajina_warnings(krajina_core_benchmarks)
  endif()
endif()
