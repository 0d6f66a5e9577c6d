find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB CLAYDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(claydem_tests ${CLAYDEM_TEST_SOURCES})
target_link_libraries(claydem_tests PRIVATE claydem_lib GTest::gtest_main)
target_compile_definitions(claydem_tests PRIVATE
  CLAYDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CLAYDEM_BINARY="$<TARGET_FILE:claydem>")
add_dependencies(claydem_tests claydem)
gtest_discover_tests(claydem_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit ENVIRONMENT GOMP_SPINCOUNT=20000)
