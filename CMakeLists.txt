cmake_minimum_required(VERSION 3.20)
project(gearopt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GEAROPT_WERROR "Treat warnings as errors" OFF)
option(GEAROPT_BUILD_TESTS "Build the test suite" ON)
option(GEAROPT_BUILD_BENCH "Build the Google Benchmark suite" ON)
# The Python module needs pybind11 and Python's headers (scripts/setup.sh --test installs them).
option(GEAROPT_BUILD_PYTHON "Build the Python module gearopt (pybind11)" ON)
# MPI: `gearopt map`, `sweep`, `report` and a dynamic or robust `optimise` split their work across
# the ranks of mpirun/srun (Debian: libopenmpi-dev, openmpi-bin; scripts/setup.sh --test installs them).
option(GEAROPT_MPI "Split map, sweep, report and dynamic or robust optimise work across MPI ranks" OFF)
set(GEAROPT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

set(GEAROPT_WARNINGS -Wall -Wextra -Wshadow -Wconversion)
# GCC 12 at -O3 reports -Wrestrict inside std::string's own memcpy for ordinary string
# concatenation (GCC bug 105651, fixed in GCC 13): a false positive, not ours to fix.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND GEAROPT_WARNINGS -Wno-restrict)
endif()
if(GEAROPT_WERROR)
  list(APPEND GEAROPT_WARNINGS -Werror)
endif()
if(GEAROPT_SANITIZE)
  # Every report is an error: the sanitizer job must fail, not print and carry on.
  add_compile_options(-fsanitize=${GEAROPT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${GEAROPT_SANITIZE})
endif()

# Fuzzing (scripts/fuzz.sh): a build of its own, with clang, of the input readers and their
# libFuzzer targets only.
option(GEAROPT_FUZZ "Build only the libFuzzer targets of the input readers (needs clang)" OFF)
if(GEAROPT_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# The libraries go into the Python module (a shared object) as well as the executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# Charts: PLplot's C++ API with its cairo drivers (pngcairo, svgcairo), from Debian's libplplot-dev
# and plplot-driver-cairo; PLplot ships pkg-config files, not CMake ones.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++ plplot)

# models/: the DANST physics. No I/O.
file(GLOB GEAROPT_MODEL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/*.cpp)
add_library(gearopt_models STATIC ${GEAROPT_MODEL_SOURCES})
# Installed, the headers live under include/gearopt/ and include each other as <gearopt/…>
# (cmake/install_headers.cmake): a consumer's include path holds include/ alone.
target_include_directories(gearopt_models PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gearopt_models PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_options(gearopt_models PRIVATE ${GEAROPT_WARNINGS})

# optim/: searches and fits over the models.
file(GLOB GEAROPT_OPTIM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/optim/*.cpp)
if(GEAROPT_OPTIM_SOURCES)
  find_package(NLopt REQUIRED)
  find_package(Ceres REQUIRED)
  # Boost.Random's Sobol sequence and Boost.Math's inverse error function (header-only, Debian
  # libboost-dev): the tolerance samples.
  find_package(Boost 1.74 REQUIRED)
  # pagmo2's NSGA-II (Debian libpagmo-dev): the Pareto front of two objectives.
  find_package(Pagmo REQUIRED)
  add_library(gearopt_optim STATIC ${GEAROPT_OPTIM_SOURCES})
  target_link_libraries(gearopt_optim PUBLIC gearopt_models NLopt::nlopt Ceres::ceres Boost::headers Pagmo::pagmo)
else()
  add_library(gearopt_optim INTERFACE)
  target_link_libraries(gearopt_optim INTERFACE gearopt_models)
endif()
if(TARGET gearopt_optim AND GEAROPT_OPTIM_SOURCES)
  target_compile_options(gearopt_optim PRIVATE ${GEAROPT_WARNINGS})
endif()

# The libraries `gearopt --version` and the JSON "run" section name, with the versions found here:
# the one place to list a new dependency.
set(GEAROPT_DEPENDENCY_VERSIONS
    "NLopt=${NLopt_VERSION}" "Ceres=${Ceres_VERSION}" "Eigen=${Eigen3_VERSION}" "yaml-cpp=${yaml-cpp_VERSION}"
    "nlohmann_json=${nlohmann_json_VERSION}" "CLI11=${CLI11_VERSION}" "PLplot=${PLPLOT_plplot_VERSION}"
    "pagmo2=${Pagmo_VERSION}" "Boost=${Boost_VERSION}")
if(GEAROPT_MPI)
  # The C API from C++, without the C++ bindings MPI-3 removed. An MPI build names the MPI
  # standard its library implements, so a run record says whether ranks were possible.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI REQUIRED COMPONENTS CXX)
  list(APPEND GEAROPT_DEPENDENCY_VERSIONS "MPI=${MPI_CXX_VERSION}")
endif()

# src/: the core (input, studies, the computation layer, the parallel runners, reports, the
# explorer's page, the C++ facade) and, apart from it, the faces that need more: the command line
# (CLI11), the Python module (pybind11) and the explorer's JavaScript bindings (em++ only,
# scripts/build-explorer.sh).
file(GLOB_RECURSE GEAROPT_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM GEAROPT_CORE_SOURCES ${PROJECT_SOURCE_DIR}/src/main.cpp)
list(FILTER GEAROPT_CORE_SOURCES EXCLUDE REGEX "/src/(python|cli|explorer/wasm)/")
file(GLOB GEAROPT_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
# The git commit, found at every build (not only at configure time) by cmake/build_info.cmake; the
# file is rewritten only when the commit or a version changes.
set(GEAROPT_BUILD_INFO_CPP ${PROJECT_BINARY_DIR}/generated/build_info_values.cpp)
add_custom_target(gearopt_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${GEAROPT_BUILD_INFO_CPP}
          "-DVERSIONS=${GEAROPT_DEPENDENCY_VERSIONS}" -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${GEAROPT_BUILD_INFO_CPP}
  COMMENT "" VERBATIM)
add_library(gearopt_core STATIC ${GEAROPT_CORE_SOURCES} ${GEAROPT_BUILD_INFO_CPP})
add_dependencies(gearopt_core gearopt_build_info)
target_link_libraries(gearopt_core PUBLIC gearopt_optim yaml-cpp nlohmann_json::nlohmann_json PkgConfig::PLPLOT)
target_compile_definitions(gearopt_core PUBLIC GEAROPT_VERSION="${PROJECT_VERSION}")
if(GEAROPT_MPI)
  # Only src/parallel/batch.cpp talks to MPI: the definition stays private, the library links it.
  target_link_libraries(gearopt_core PRIVATE MPI::MPI_CXX)
  target_compile_definitions(gearopt_core PRIVATE GEAROPT_MPI=1)
endif()
target_compile_options(gearopt_core PRIVATE ${GEAROPT_WARNINGS})
# Where `gearopt explore` and `report` find the explorer's assets (WebAssembly module, chart
# library, page), which scripts/build-explorer.sh writes there; GEAROPT_EXPLORER_DIR overrides it
# at run time (docs/explore.md).
set(GEAROPT_EXPLORER_ASSETS "${PROJECT_BINARY_DIR}/explorer" CACHE PATH "Folder of the relief explorer's built assets")
set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/explorer/page.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             GEAROPT_EXPLORER_ASSETS="${GEAROPT_EXPLORER_ASSETS}")

# The command line: CLI11 is its alone.
add_library(gearopt_cli STATIC ${GEAROPT_CLI_SOURCES})
target_link_libraries(gearopt_cli PUBLIC gearopt_core PRIVATE CLI11::CLI11)
target_compile_options(gearopt_cli PRIVATE ${GEAROPT_WARNINGS})

add_executable(gearopt src/main.cpp)
target_link_libraries(gearopt PRIVATE gearopt_cli)
target_compile_options(gearopt PRIVATE ${GEAROPT_WARNINGS})

# The C++ package: find_package(gearopt) → gearopt::gearopt, the core without the command line,
# and its dependencies (cmake/gearoptConfig.cmake.in finds those again). The public headers are
# the facade src/api/gearopt.hpp and what it includes, installed under include/gearopt/ with their
# includes as <gearopt/…> (cmake/install_headers.cmake; scripts/test-package.sh checks them).
add_library(gearopt_package INTERFACE)
target_link_libraries(gearopt_package INTERFACE gearopt_core)
add_library(gearopt::gearopt ALIAS gearopt_package)
set_target_properties(gearopt_package PROPERTIES EXPORT_NAME gearopt)
set_target_properties(gearopt_models PROPERTIES EXPORT_NAME models)
set_target_properties(gearopt_optim PROPERTIES EXPORT_NAME optim)
set_target_properties(gearopt_core PROPERTIES EXPORT_NAME core)
install(TARGETS gearopt)
install(TARGETS gearopt_models gearopt_optim gearopt_core gearopt_package EXPORT gearoptTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(CODE "set(GEAROPT_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
set(GEAROPT_HEADER_ROOT \"src/api/gearopt.hpp\")
set(GEAROPT_INCLUDE_DESTINATION \"${CMAKE_INSTALL_INCLUDEDIR}/gearopt\")")
install(SCRIPT cmake/install_headers.cmake)
set(GEAROPT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gearopt)
install(EXPORT gearoptTargets NAMESPACE gearopt:: DESTINATION ${GEAROPT_CMAKE_DIR})
configure_package_config_file(cmake/gearoptConfig.cmake.in ${PROJECT_BINARY_DIR}/gearoptConfig.cmake
                              INSTALL_DESTINATION ${GEAROPT_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gearoptConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gearoptConfig.cmake ${PROJECT_BINARY_DIR}/gearoptConfigVersion.cmake
        DESTINATION ${GEAROPT_CMAKE_DIR})

if(GEAROPT_BUILD_PYTHON)
  # Debian's python3 (with numpy) by default: the python3 on PATH may be another one, e.g. a pyenv's.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  pybind11_add_module(gearopt_python MODULE NO_EXTRAS ${PROJECT_SOURCE_DIR}/src/python/module.cpp
                      ${PROJECT_SOURCE_DIR}/src/python/convert.cpp)
  target_link_libraries(gearopt_python PRIVATE gearopt_core)
  target_compile_options(gearopt_python PRIVATE ${GEAROPT_WARNINGS})
  # build/python/gearopt.cpython-*.so: PYTHONPATH=build/python python3 -c "import gearopt"
  set_target_properties(gearopt_python PROPERTIES OUTPUT_NAME gearopt
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
  set(GEAROPT_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
      "Where cmake --install puts the Python module (relative to the prefix)")
  install(TARGETS gearopt_python LIBRARY DESTINATION ${GEAROPT_PYTHON_INSTALL_DIR})
endif()

if(GEAROPT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  # The chart tests decode the PNGs (libpng) and parse the SVGs (expat).
  pkg_check_modules(TEST_PNG REQUIRED IMPORTED_TARGET libpng)
  pkg_check_modules(TEST_EXPAT REQUIRED IMPORTED_TARGET expat)
  file(GLOB_RECURSE GEAROPT_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(gearopt_tests ${GEAROPT_TEST_SOURCES})
  target_link_libraries(gearopt_tests PRIVATE gearopt_core GTest::gtest GTest::gtest_main PkgConfig::TEST_PNG
                        PkgConfig::TEST_EXPAT)
  # The tests' own code is checks and fixtures, not hot loops (the library they call keeps the build
  # type's -O3): at -O1 their 80 files compile in 70 % of -O3's time (GCC 12, 6 of them measured:
  # 57 s -> 41 s), which CI's 45-minute budget needs.
  target_compile_options(gearopt_tests PRIVATE ${GEAROPT_WARNINGS} $<$<CONFIG:Release>:-O1>)
  target_compile_definitions(gearopt_tests PRIVATE
    GEAROPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GEAROPT_BINARY="$<TARGET_FILE:gearopt>"
    GEAROPT_MPI_BUILD="$<IF:$<BOOL:${GEAROPT_MPI}>,1,0>"
    GEAROPT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(gearopt_tests gearopt)
  # The explorer's evaluations built natively, for the WebAssembly-against-native tests of the
  # slice models (tests/python/test_explorer.py): only where the Python tests can run.
  if(GEAROPT_BUILD_PYTHON)
    add_executable(gearopt_explorer_native ${PROJECT_SOURCE_DIR}/tests/explorer/evaluate_native.cpp)
    target_link_libraries(gearopt_explorer_native PRIVATE gearopt_core)
    target_compile_options(gearopt_explorer_native PRIVATE ${GEAROPT_WARNINGS})
    add_dependencies(gearopt_tests gearopt_explorer_native)
  endif()
  include(GoogleTest)
  # Each test writes its XML report (with the figures RecordProperty records) into build/test-xml/,
  # from which scripts/validation-page.py renders docs/validation.md. Each test has 600 s (the
  # longest take about 30 s in Release at load, a few minutes under the sanitizers): a hung test fails
  # instead of holding the run until CI's limit.
  gtest_discover_tests(gearopt_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       XML_OUTPUT_DIR ${PROJECT_BINARY_DIR}/test-xml PROPERTIES TIMEOUT 600)
endif()

if(GEAROPT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB GEAROPT_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  if(GEAROPT_BENCH_SOURCES)
    add_executable(gearopt_bench ${GEAROPT_BENCH_SOURCES})
    target_link_libraries(gearopt_bench PRIVATE gearopt_core benchmark::benchmark benchmark::benchmark_main)
    target_compile_definitions(gearopt_bench PRIVATE GEAROPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
