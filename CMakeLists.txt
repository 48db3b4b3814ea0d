cmake_minimum_required(VERSION 3.18)
project(nullspace VERSION 0.1.0 LANGUAGES CXX)

# nullspace: learning null-space policies from constrained demonstrations.
# One library (`nullspace::nullspace`), one command-line app (`nullspace`),
# one test binary (`nullspace_tests`) and benchmarks.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NULLSPACE_BUILD_TESTS "Build the tests" ON)
option(NULLSPACE_BUILD_BENCH "Build the benchmarks" ON)
option(NULLSPACE_BUILD_FUZZERS "Build libFuzzer targets (clang only)" OFF)
set(NULLSPACE_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")
# The Python module (python/) needs pybind11; a sanitized or fuzzing build
# cannot be loaded into a plain interpreter, so it is off there by default.
if(NULLSPACE_SANITIZE OR NULLSPACE_BUILD_FUZZERS)
  set(python_default OFF)
else()
  set(python_default ON)
endif()
option(NULLSPACE_BUILD_PYTHON "Build the Python module (when pybind11 is found)"
       ${python_default})

if(NULLSPACE_SANITIZE)
  add_compile_options(-fsanitize=${NULLSPACE_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${NULLSPACE_SANITIZE})
endif()

# Fuzzers need the library's coverage too, not only the targets'.
if(NULLSPACE_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(nanoflann REQUIRED)
# fast_float (libfast-float-dev, header-only): the CSV reader's number parsing.
find_package(FastFloat REQUIRED)
find_package(Threads REQUIRED)
# HDF5 (libhdf5-dev, its C API): recordings stored as HDF5 datasets
# (datasets/io/hdf5_reader.h). Through pkg-config: CMake's FindHDF5 needs the C
# language enabled, here and in every project that links the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
# OpenBLAS (libopenblas-dev) for the normal-equations accumulation
# (solvers/linalg/blas.h); the library calls openblas_set_num_threads, so it must be
# OpenBLAS, not another BLAS.
set(BLA_VENDOR OpenBLAS)
find_package(BLAS REQUIRED)
# Robots from URDF (datasets/robot/): urdfdom parses the file, Orocos KDL
# computes kinematics and dynamics (cmake/FindRobotKinematics.cmake).
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(RobotKinematics REQUIRED)

# One version number: project(VERSION) above, generated into
# <build>/generated/nullspace/version.h (installed as nullspace/version.h).
set(NULLSPACE_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(cmake/version.h.in ${NULLSPACE_GENERATED_DIR}/nullspace/version.h
               @ONLY)

# Warnings on every target; NULLSPACE_WERROR makes them errors (CI).
# CI sets it through the environment (NULLSPACE_WERROR=ON), so that the
# README's own build command is the one it runs.
set(nullspace_werror_default OFF)
if(DEFINED ENV{NULLSPACE_WERROR})
  set(nullspace_werror_default $ENV{NULLSPACE_WERROR})
endif()
option(NULLSPACE_WERROR "Treat compiler warnings as errors"
       ${nullspace_werror_default})
function(nullspace_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(NULLSPACE_WERROR)
    # GCC 12 reports a 16-byte SSE store in Eigen's inlined assignment as an
    # over-read (tests/solvers/methods/euclid_reconstruction_test.cc): a known false
    # positive, left a warning.
    # Clang's note that a requested `omp simd` loop was not vectorised
    # (problems/rows/projected_gradient_rows.cc) is advice, not a defect.
    target_compile_options(${target} PRIVATE -Werror
      $<$<CXX_COMPILER_ID:GNU>:-Wno-error=stringop-overread>
      $<$<CXX_COMPILER_ID:Clang>:-Wno-error=pass-failed>)
  endif()
endfunction()

# <nullspace/…> includes: in the build tree a link
# <build>/include/nullspace → the source root; installed headers
# live in <prefix>/include/nullspace/.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/include)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_BINARY_DIR}/include/nullspace SYMBOLIC)

# The library's files: explicit lists (cmake/sources.cmake).
include(cmake/sources.cmake)
include(cmake/check_sources.cmake)
nullspace_check_sources(base datasets models problems solvers)

# The runtime: the models and their model files only (Eigen and
# nlohmann-json; no Ceres, SuiteSparse, OpenBLAS or glog), for a controller
# that only evaluates a learnt policy (examples/controller_loop.cc).
add_library(nullspace_runtime ${NULLSPACE_RUNTIME_SOURCES})
add_library(nullspace::runtime ALIAS nullspace_runtime)
target_include_directories(nullspace_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_include_directories(nullspace_runtime PUBLIC
  $<BUILD_INTERFACE:${NULLSPACE_GENERATED_DIR}>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(nullspace_runtime
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
nullspace_warnings(nullspace_runtime)
set_target_properties(nullspace_runtime PROPERTIES
  EXPORT_NAME runtime POSITION_INDEPENDENT_CODE ON)

add_library(nullspace ${NULLSPACE_SOURCES})
add_library(nullspace::nullspace ALIAS nullspace)
target_include_directories(nullspace PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_link_libraries(nullspace
  PUBLIC nullspace_runtime Eigen3::Eigen Ceres::ceres
         nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp glog::glog nanoflann::nanoflann FastFloat::fast_float
          Threads::Threads
          BLAS::BLAS PkgConfig::HDF5 RobotKinematics::RobotKinematics)
nullspace_warnings(nullspace)
# The row builder's exp loop calls libmvec's vector exp (see the file).
set_source_files_properties(problems/rows/projected_gradient_rows.cc PROPERTIES
  COMPILE_OPTIONS "-fopenmp-simd;-fno-math-errno")
set_target_properties(nullspace PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The command-line app.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS app/*.cc)
add_executable(nullspace_app ${APP_SOURCES})
set_target_properties(nullspace_app PROPERTIES OUTPUT_NAME nullspace)
target_link_libraries(nullspace_app PRIVATE nullspace gflags glog::glog)
nullspace_warnings(nullspace_app)
# Open MPI (libopenmpi-dev, openmpi-bin): `mpirun -np P nullspace solve`
# spreads one solve over P processes (app/processes.h, docs/scaling.md).
# Only the app links MPI; the library talks to base/communicator.h.
find_package(MPI COMPONENTS CXX QUIET)
option(NULLSPACE_MPI "Build the app for mpirun (when MPI is found)" ${MPI_CXX_FOUND})
if(NULLSPACE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(nullspace_app PRIVATE MPI::MPI_CXX)
  target_compile_definitions(nullspace_app PRIVATE NULLSPACE_WITH_MPI=1
                           OMPI_SKIP_MPICXX=1)
endif()

# Examples of embedding the library: each examples/*.cc is one program
# (examples/consumer/ is a separate outside project, not built here).
file(GLOB EXAMPLE_SOURCES CONFIGURE_DEPENDS examples/*.cc)
# The controller only evaluates a model: the runtime is all it links.
set(NULLSPACE_RUNTIME_EXAMPLES controller_loop)
foreach(src ${EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  nullspace_warnings(${name})
  if(name IN_LIST NULLSPACE_RUNTIME_EXAMPLES)
    target_link_libraries(${name} PRIVATE nullspace_runtime)
  else()
    target_link_libraries(${name} PRIVATE nullspace)
  endif()
endforeach()

if(NULLSPACE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cc)
  list(APPEND TEST_SOURCES tests/test_util.cc)
  add_executable(nullspace_tests ${TEST_SOURCES})
  nullspace_warnings(nullspace_tests)
  target_link_libraries(nullspace_tests PRIVATE nullspace glog::glog GTest::gtest
                        GTest::gtest_main PkgConfig::HDF5)
  # kdl_parser (libkdl-parser-dev), the ROS converter from URDF to KDL, only
  # as the reference that the library's own conversion is checked against:
  # its Debian build links roscpp and libpython (0.2 s more at every start),
  # too heavy for the library and the app.
  find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
  find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)
  target_include_directories(nullspace_tests PRIVATE ${KDL_PARSER_INCLUDE_DIR})
  target_link_libraries(nullspace_tests PRIVATE ${KDL_PARSER_LIBRARY} tinyxml2
                        tinyxml)
  target_compile_definitions(nullspace_tests PRIVATE
    NULLSPACE_APP="$<TARGET_FILE:nullspace_app>"
    NULLSPACE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  if(NULLSPACE_MPI)
    # tests/mpi/: the app under mpirun.
    target_compile_definitions(nullspace_tests PRIVATE
      NULLSPACE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  add_dependencies(nullspace_tests nullspace_app)
  include(GoogleTest)
  gtest_discover_tests(nullspace_tests DISCOVERY_TIMEOUT 120
                       TEST_LIST nullspace_tests_TESTS
                       PROPERTIES TIMEOUT 900)
  # Labels unit / accuracy / e2e / slow by test name (cmake/test_labels.cmake),
  # applied by ctest after the discovered tests are added.
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               ${CMAKE_CURRENT_SOURCE_DIR}/cmake/test_labels.cmake)
  # No installed header includes an internal one.
  add_test(NAME InstalledHeaders.IncludeNoInternalHeader
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                   "-DPUBLIC_HEADERS=${NULLSPACE_PUBLIC_HEADERS}"
                   "-DINTERNAL_HEADERS=${NULLSPACE_INTERNAL_HEADERS}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_installed_headers.cmake)
  set_tests_properties(InstalledHeaders.IncludeNoInternalHeader
                       PROPERTIES LABELS unit)
endif()

# The Python module, built against Debian's interpreter (/usr/bin/python3,
# the one python3-numpy belongs to) unless Python3_EXECUTABLE says otherwise.
if(NULLSPACE_BUILD_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "nullspace: pybind11 or Python 3 not found, no Python module")
  endif()
endif()

if(NULLSPACE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS bench/*_benchmark.cc)
  foreach(src ${BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    nullspace_warnings(${name})
    target_link_libraries(${name} PRIVATE nullspace benchmark::benchmark
                          glog::glog)
    target_compile_definitions(${name} PRIVATE
      NULLSPACE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endforeach()
endif()

if(NULLSPACE_BUILD_FUZZERS)
  file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS tests/fuzz/*_fuzzer.cc)
  foreach(src ${FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    nullspace_warnings(${name})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE nullspace)
  endforeach()
endif()

# Installation: headers, library, app and a CMake package so that an outside
# project can `find_package(nullspace)` and link `nullspace::nullspace`.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# Only the public headers are installed.
foreach(rel ${NULLSPACE_PUBLIC_HEADERS})
  set(header ${CMAKE_CURRENT_SOURCE_DIR}/${rel})
  get_filename_component(dir ${rel} DIRECTORY)
  install(FILES ${header}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/nullspace/${dir})
endforeach()
install(FILES ${NULLSPACE_GENERATED_DIR}/nullspace/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/nullspace)
install(TARGETS nullspace_runtime EXPORT nullspaceRuntimeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT nullspaceRuntimeTargets NAMESPACE nullspace::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nullspace)
install(TARGETS nullspace EXPORT nullspaceTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS nullspace_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT nullspaceTargets NAMESPACE nullspace::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nullspace)
configure_package_config_file(cmake/nullspaceConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/nullspaceConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nullspace)
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/nullspaceConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nullspaceConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/nullspaceConfigVersion.cmake
              cmake/FindRobotKinematics.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nullspace)
