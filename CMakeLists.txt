cmake_minimum_required(VERSION 3.22)
project(claydem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CLAYDEM_SANITIZE "Build with address + undefined behaviour sanitizers" OFF)
option(CLAYDEM_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # sparse solver of the barrier flow model
find_package(Qhull REQUIRED)  # the packing's Delaunay triangulation (analysis/packing_dual)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)  # the pictures' writer (io/png_write)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)  # calibration optimiser
# MPI (OpenMPI from Debian): `mpirun -np N claydem calibrate` spreads the fresh-sample
# checks over ranks (calibrate/distributed.h). Optional: without it there is one rank.
find_package(MPI COMPONENTS CXX)

# -ffp-contract=off: no fused multiply-add contraction, so that the same source gives the
# same bits whatever the vectorisation or chunking chosen for a thread count.
add_compile_options(-Wall -Wextra -ffp-contract=off)
if(CLAYDEM_SANITIZE)
  # -O1 (the level the sanitizers' documentation advises) and line tables only (-g1): reports
  # still name the file and line, and the sanitizer build compiles in much less time
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library, one static target per layer of the one-way house (docs/architecture.md): a
# layer links only the layers under it, so a call that goes upwards fails to link.
#   core <- contact <- step <- generate; step <- analysis; analysis, generate <- scenario
#   scenario, step <- io <- run (the generic stage run) <- report (figures, report.html)
#   <- lab (the laboratory) <- field (the cover analyses, a scenario's run) <- calibrate
#   <- study
# A layer's headers include the headers of the layers under it, so those links are PUBLIC.
# The packages a layer uses only in its .cpp files are PRIVATE (_PRIVATE_DEPS): a layer above
# cannot reach Eigen, Qhull, toml++, Cairo, libpng, NLopt or MPI through it. All layers share
# one include root (src), so the build cannot refuse an upward #include by itself;
# tests/house/layers_test.cpp does, against the links declared here.
# claydem_lib is all of them (the program, the Python module, the tests and the benchmarks).
set(CLAYDEM_LAYERS core contact step generate analysis scenario io run report lab field calibrate study)
set(CLAYDEM_LAYER_core_DEPS OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
set(CLAYDEM_LAYER_contact_DEPS claydem_core)
set(CLAYDEM_LAYER_step_DEPS claydem_contact)
set(CLAYDEM_LAYER_generate_DEPS claydem_step)
set(CLAYDEM_LAYER_analysis_DEPS claydem_step)
set(CLAYDEM_LAYER_analysis_PRIVATE_DEPS Eigen3::Eigen Qhull::qhull_r)
set(CLAYDEM_LAYER_scenario_DEPS claydem_analysis claydem_generate)
set(CLAYDEM_LAYER_io_DEPS claydem_scenario)
set(CLAYDEM_LAYER_io_PRIVATE_DEPS tomlplusplus::tomlplusplus PkgConfig::CAIRO PkgConfig::PNG)
set(CLAYDEM_LAYER_run_DEPS claydem_io)
set(CLAYDEM_LAYER_report_DEPS claydem_run)
set(CLAYDEM_LAYER_lab_DEPS claydem_report)
set(CLAYDEM_LAYER_field_DEPS claydem_lab)
set(CLAYDEM_LAYER_calibrate_DEPS claydem_field)
set(CLAYDEM_LAYER_calibrate_PRIVATE_DEPS PkgConfig::NLOPT)
set(CLAYDEM_LAYER_study_DEPS claydem_calibrate)
foreach(layer IN LISTS CLAYDEM_LAYERS)
  file(GLOB CLAYDEM_LAYER_SOURCES CONFIGURE_DEPENDS src/claydem/${layer}/*.cpp)
  add_library(claydem_${layer} STATIC ${CLAYDEM_LAYER_SOURCES})
  # position-independent: the library also goes into the Python module (a shared object)
  set_property(TARGET claydem_${layer} PROPERTY POSITION_INDEPENDENT_CODE ON)
  target_include_directories(claydem_${layer} PUBLIC src)
  target_compile_definitions(claydem_${layer} PUBLIC CLAYDEM_VERSION="${PROJECT_VERSION}")
  target_link_libraries(claydem_${layer} PUBLIC ${CLAYDEM_LAYER_${layer}_DEPS}
                        PRIVATE ${CLAYDEM_LAYER_${layer}_PRIVATE_DEPS})
endforeach()
# The headers most translation units parse (the standard library's containers and streams,
# nlohmann/json): compiled once per build instead of once per file.
target_precompile_headers(claydem_core PRIVATE <vector> <string> <algorithm> <cmath> <sstream>
                          <fstream> <nlohmann/json.hpp>)
foreach(layer contact step generate analysis scenario io run report lab field study)
  target_precompile_headers(claydem_${layer} REUSE_FROM claydem_core)
endforeach()
if(MPI_CXX_FOUND AND NOT CLAYDEM_SANITIZE)
  target_link_libraries(claydem_calibrate PRIVATE MPI::MPI_CXX)
  target_compile_definitions(claydem_calibrate PRIVATE CLAYDEM_HAVE_MPI)
endif()
add_library(claydem_lib INTERFACE)
target_link_libraries(claydem_lib INTERFACE claydem_study)

# The built-in default scenario is embedded in the program.
set(CLAYDEM_DEFAULT_SCENARIO ${CMAKE_SOURCE_DIR}/scenarios/cap_cover.toml)
file(READ ${CLAYDEM_DEFAULT_SCENARIO} CLAYDEM_DEFAULT_SCENARIO_TEXT)
configure_file(app/default_scenario.cpp.in ${CMAKE_BINARY_DIR}/generated/default_scenario.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CLAYDEM_DEFAULT_SCENARIO})

add_executable(claydem app/main.cpp app/check_command.cpp
               ${CMAKE_BINARY_DIR}/generated/default_scenario.cpp)
target_link_libraries(claydem PRIVATE claydem_lib CLI11::CLI11 tomlplusplus::tomlplusplus)

# The Python module (pybind11 from Debian, docs/python.md): build/python/claydem*.so, for
# Debian's python3 (/usr/bin/python3, where numpy and matplotlib come from). Not in the
# sanitizer build.
option(CLAYDEM_PYTHON "Build the Python module" ON)
if(CLAYDEM_PYTHON AND NOT CLAYDEM_SANITIZE)
  if(EXISTS /usr/bin/python3 AND NOT Python_EXECUTABLE)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(claydem_python python/module.cpp python/scenario_bindings.cpp
                      python/run_bindings.cpp python/flow_bindings.cpp python/model_bindings.cpp)
  target_link_libraries(claydem_python PRIVATE claydem_lib)
  set_target_properties(claydem_python PROPERTIES OUTPUT_NAME claydem
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
endif()

# The peers' benchmark problems (../shared/peers beside the checkout): the bench programs and
# the golden test of their state hashes read them from here.
set(CLAYDEM_PEERS_DIR "${CMAKE_SOURCE_DIR}/../shared/peers" CACHE PATH
    "Folder of the peers' benchmark state files (p3_N10000.xyr, ...)")
enable_testing()
if(CLAYDEM_BUILD_BENCH AND NOT CLAYDEM_SANITIZE)
  add_subdirectory(bench)
endif()
add_subdirectory(tests)

# Installation (Debian layout, GNUInstallDirs): `cmake --install build --prefix PREFIX` puts
# the program in PREFIX/bin, the Python module where Debian's python3 looks under the prefix,
# and the scenarios, documentation and examples in PREFIX/share/claydem. The scenarios keep
# their tree: the study and calibration files name their base scenarios, and a cap cover its
# reference curves, relative to themselves (scenario = "../cover_plate.toml").
include(GNUInstallDirs)
install(TARGETS claydem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET claydem_python)
  # Debian's python3 reads PREFIX/lib/python3/dist-packages for PREFIX /usr (the .deb); under
  # /usr/local it reads lib/python3.X/dist-packages instead (set this, or use PYTHONPATH).
  set(CLAYDEM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
      "Folder of the installed Python module, relative to the install prefix")
  install(TARGETS claydem_python LIBRARY DESTINATION ${CLAYDEM_PYTHON_INSTALL_DIR})
endif()
set(CLAYDEM_INSTALL_SHAREDIR ${CMAKE_INSTALL_DATADIR}/claydem)
install(DIRECTORY scenarios/ DESTINATION ${CLAYDEM_INSTALL_SHAREDIR}/scenarios)
install(DIRECTORY docs/ DESTINATION ${CLAYDEM_INSTALL_SHAREDIR}/docs)
if(EXISTS ${CMAKE_SOURCE_DIR}/examples)
  install(DIRECTORY examples/ DESTINATION ${CLAYDEM_INSTALL_SHAREDIR}/examples
          USE_SOURCE_PERMISSIONS PATTERN "__pycache__" EXCLUDE)
  # examples/lab_test.py's default scenario (../tests/data/lab/clay_small.toml beside it), the
  # reduced laboratory series of the test suite
  install(DIRECTORY tests/data/lab/ DESTINATION ${CLAYDEM_INSTALL_SHAREDIR}/tests/data/lab
          FILES_MATCHING PATTERN "*.toml")
endif()
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# A Debian package: `cd build && cpack -G DEB` gives claydem_<version>_amd64.deb, installed
# under /usr (the program in /usr/bin, the module in /usr/lib/python3/dist-packages).
set(CPACK_PACKAGE_NAME claydem)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "claydem developers")
set(CPACK_PACKAGE_CONTACT "claydem developers <dev@claydem>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "2D discrete element engine and virtual laboratory for cohesive soils")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "claydem developers <dev@claydem>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# the extended description (CPack puts the summary above it as the synopsis line)
string(CONCAT CPACK_DEBIAN_PACKAGE_DESCRIPTION
       "claydem simulates discs, rigid two-disc sand clusters, walls, linear contacts and\n"
       "contact bonds in 2D. It runs the virtual geotechnical laboratory (biaxial, unconfined,\n"
       "direct tension and Brazilian tests), calibrates micro parameters from macro targets,\n"
       "and says whether a landfill's compacted clay cap cover cracks under differential\n"
       "settlement, and when. It ships the claydem program, a Python 3 module, the scenarios,\n"
       "the documentation and examples (/usr/share/claydem).")
# The shared libraries' packages from dpkg-shlibdeps (dpkg-dev); without it, the Debian 12
# packages of the libraries the program and the module link (ldd, dpkg -S).
find_program(CLAYDEM_DPKG_SHLIBDEPS dpkg-shlibdeps)
set(CLAYDEM_DEB_DEPENDS "")
if(CLAYDEM_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)
  list(APPEND CLAYDEM_DEB_DEPENDS libc6 libgcc-s1 libstdc++6 libgomp1 libtomlplusplus3
       libqhull-r8.0 libcairo2 libpng16-16 libnlopt-cxx0)
  if(MPI_CXX_FOUND AND NOT CLAYDEM_SANITIZE)
    list(APPEND CLAYDEM_DEB_DEPENDS libopenmpi3)
  endif()
endif()
if(TARGET claydem_python)
  # the module's ABI is this Python's minor version; numpy for its arrays
  math(EXPR CLAYDEM_PY_NEXT_MINOR "${Python_VERSION_MINOR} + 1")
  list(APPEND CLAYDEM_DEB_DEPENDS "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}~)"
       "python3 (<< ${Python_VERSION_MAJOR}.${CLAYDEM_PY_NEXT_MINOR})" python3-numpy)
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-matplotlib")
endif()
list(JOIN CLAYDEM_DEB_DEPENDS ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
include(CPack)
