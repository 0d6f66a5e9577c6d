find_package(GTest REQUIRED)
include(GoogleTest)
# Unit tests, one folder per layer of src/claydem/ (tests/contact/ tests src/claydem/contact/,
# and so on): label unit, also run under the sanitizers.
file(GLOB CLAYDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cpp)
list(FILTER CLAYDEM_TEST_SOURCES EXCLUDE REGEX "/tests/(integration|cli|python|install|data)/")
add_executable(claydem_tests ${CLAYDEM_TEST_SOURCES})
target_include_directories(claydem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# the unit tests of a layer also reach the packages private to it (toml++, Cairo)
target_link_libraries(claydem_tests PRIVATE claydem_lib GTest::gtest_main tomlplusplus::tomlplusplus
                      PkgConfig::CAIRO)
target_compile_definitions(claydem_tests PRIVATE
  CLAYDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CLAYDEM_BINARY="$<TARGET_FILE:claydem>")
add_dependencies(claydem_tests claydem)
gtest_discover_tests(claydem_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit ENVIRONMENT GOMP_SPINCOUNT=20000)

# The command line's tests (tests/cli/: the claydem program run on scenarios and on the
# bad-input corpus): label integration_cli (so `ctest -L integration` and `-L cli` both take
# them); short enough to run under the sanitizers too (the test command runs the labels unit
# and cli there).
add_executable(claydem_cli_tests cli/cli_test.cpp)
target_link_libraries(claydem_cli_tests PRIVATE claydem_lib GTest::gtest_main)
target_compile_definitions(claydem_cli_tests PRIVATE
  CLAYDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CLAYDEM_BINARY="$<TARGET_FILE:claydem>")
add_dependencies(claydem_cli_tests claydem)
gtest_discover_tests(claydem_cli_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS integration_cli ENVIRONMENT GOMP_SPINCOUNT=20000)

# End-to-end runs of whole scenarios: not built under the sanitizers (too slow to run there;
# the test command runs only the unit tests in that build).
if(NOT CLAYDEM_SANITIZE)
  file(GLOB CLAYDEM_INTEGRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.cpp)
  add_executable(claydem_integration_tests ${CLAYDEM_INTEGRATION_SOURCES})
  target_link_libraries(claydem_integration_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(claydem_integration_tests PRIVATE
    CLAYDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CLAYDEM_BINARY="$<TARGET_FILE:claydem>")
  add_dependencies(claydem_integration_tests claydem)
  if(TARGET claydem_peers_bench)
    add_dependencies(claydem_integration_tests claydem_peers_bench)
    target_compile_definitions(claydem_integration_tests PRIVATE
      CLAYDEM_PEERS_BENCH="$<TARGET_FILE:claydem_peers_bench>" CLAYDEM_PEERS_DIR="${CLAYDEM_PEERS_DIR}")
  else()
    target_compile_definitions(claydem_integration_tests PRIVATE
      CLAYDEM_PEERS_BENCH="" CLAYDEM_PEERS_DIR="")
  endif()
  gtest_discover_tests(claydem_integration_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS integration TIMEOUT 900)
endif()

# The Python module and the examples (pytest from Debian, label python): Release only.
if(TARGET claydem_python)
  add_test(NAME python_module_and_examples
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module_and_examples PROPERTIES LABELS python TIMEOUT 900
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CLAYDEM_SOURCE_DIR=${CMAKE_SOURCE_DIR};CLAYDEM_BINARY=$<TARGET_FILE:claydem>;GOMP_SPINCOUNT=20000;MPLBACKEND=Agg")
endif()

# The installed tree on its own: cmake --install into a scratch prefix under the build folder,
# then the installed program and Python module from another folder (tests/install/).
if(NOT CLAYDEM_SANITIZE AND TARGET claydem_python)
  add_test(NAME install_into_scratch_prefix
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_BINARY_DIR}/install-test-prefix ${Python_EXECUTABLE} ${CMAKE_COMMAND})
  set_tests_properties(install_into_scratch_prefix PROPERTIES LABELS integration TIMEOUT 600
    ENVIRONMENT "GOMP_SPINCOUNT=20000")
endif()
