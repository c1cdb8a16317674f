cmake_minimum_required(VERSION 3.20)
project(isoring VERSION 0.1.0 LANGUAGES CXX)

# Options default to "am I the top-level project", as libigl does.
set(ISORING_TOP_LEVEL OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(ISORING_TOP_LEVEL ON)
endif()
option(ISORING_BUILD_TESTS "Build the doctest suite" ${ISORING_TOP_LEVEL})
option(ISORING_WITH_CGAL "Exact geodesics through CGAL (GPL: see README)" ON)
option(ISORING_WITH_SPECTRA "Lanczos eigen solver through Spectra" ON)
option(ISORING_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISORING_TSAN "Build with ThreadSanitizer" OFF)
option(ISORING_FUZZ "Build the libFuzzer targets (clang), with ASan and UBSan throughout" OFF)
# The dense kernels (Lanczos re-orthogonalization, spectral nearest neighbours) run about twice as fast
# with the building processor's vector units (AVX2/AVX-512 and FMA). Turn off for a portable binary.
option(ISORING_NATIVE "Tune for the building machine's processor (-march=native)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(ISORING_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native ISORING_COMPILER_HAS_MARCH_NATIVE)
  if(ISORING_COMPILER_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
    # GCC 12 warns falsely inside its own AVX-512 headers (GCC bug 105593, fixed in 13).
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      add_compile_options(-Wno-maybe-uninitialized)
    endif()
  endif()
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(TBB REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
# The k-d tree of the dense maps' nearest neighbours (header only).
find_package(nanoflann REQUIRED)
# Pictures render offscreen through Mesa's OSMesa (software OpenGL: no display, no GPU).
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
find_library(OSMESA_LIBRARY OSMesa)
if(NOT OSMESA_INCLUDE_DIR OR NOT OSMESA_LIBRARY)
  message(FATAL_ERROR "OSMesa not found: install libosmesa6-dev (scripts/setup.sh does)")
endif()

set(ISORING_HAVE_CGAL OFF)
if(ISORING_WITH_CGAL)
  find_package(CGAL QUIET)
  if(CGAL_FOUND)
    set(ISORING_HAVE_CGAL ON)
  else()
    message(STATUS "CGAL not found: the exact geodesic method is left out")
  endif()
endif()
set(ISORING_HAVE_SPECTRA OFF)
if(ISORING_WITH_SPECTRA)
  find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsSolver.h)
  if(SPECTRA_INCLUDE_DIR)
    set(ISORING_HAVE_SPECTRA ON)
  else()
    message(STATUS "Spectra not found: the lanczos spectral solver is left out")
  endif()
endif()

add_library(isoring_warnings INTERFACE)
target_compile_options(isoring_warnings INTERFACE -Wall -Wextra)
if(ISORING_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ISORING_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  # Coverage instrumentation everywhere; the fuzzer's main only in the fuzz targets.
  target_compile_options(isoring_warnings INTERFACE -fsanitize=fuzzer-no-link)
  set(ISORING_SANITIZE ON)
endif()
if(ISORING_SANITIZE)
  # Stop at the first report, so a test run under the sanitizers fails on it.
  target_compile_options(isoring_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                                                    -fno-omit-frame-pointer)
  target_link_options(isoring_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(ISORING_TSAN)
  target_compile_options(isoring_warnings INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(isoring_warnings INTERFACE -fsanitize=thread)
endif()

# Algorithms: plain functions on plain data, no YAML, no engine.
file(GLOB ISORING_ALGORITHM_SOURCES CONFIGURE_DEPENDS algorithms/*.cpp)
list(FILTER ISORING_ALGORITHM_SOURCES EXCLUDE REGEX "geodesic_exact\\.cpp$")
add_library(isoring_algorithms STATIC ${ISORING_ALGORITHM_SOURCES})
target_include_directories(isoring_algorithms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isoring_algorithms PUBLIC Eigen3::Eigen TBB::tbb OpenMeshCore OpenMeshTools fmt::fmt nanoflann::nanoflann
                                          PRIVATE isoring_warnings PNG::PNG ${OSMESA_LIBRARY})
target_include_directories(isoring_algorithms PRIVATE ${OSMESA_INCLUDE_DIR})
if(ISORING_HAVE_CGAL)
  target_sources(isoring_algorithms PRIVATE algorithms/geodesic_exact.cpp)
  target_link_libraries(isoring_algorithms PRIVATE CGAL::CGAL)
  target_compile_definitions(isoring_algorithms PUBLIC ISORING_HAVE_CGAL=1)
endif()
if(ISORING_HAVE_SPECTRA)
  target_include_directories(isoring_algorithms PRIVATE ${SPECTRA_INCLUDE_DIR})
  target_compile_definitions(isoring_algorithms PUBLIC ISORING_HAVE_SPECTRA=1)
endif()

# Engine and nodes. Nodes register themselves from static initializers, so they are an
# OBJECT library: every object file is linked and no registration is dropped.
file(GLOB ISORING_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.cpp)
add_library(isoring_engine STATIC ${ISORING_ENGINE_SOURCES})
target_include_directories(isoring_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isoring_engine PUBLIC isoring_algorithms yaml-cpp TBB::tbb fmt::fmt nlohmann_json::nlohmann_json
                                      PRIVATE isoring_warnings)
target_compile_definitions(isoring_engine PUBLIC ISORING_VERSION="${PROJECT_VERSION}")
# The git commit, for the provenance run and sweep folders record: regenerated at every build.
find_package(Git QUIET)
set(ISORING_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/isoring_build_info.h)
add_custom_target(isoring_build_info
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${ISORING_BUILD_INFO}
                          -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
                  BYPRODUCTS ${ISORING_BUILD_INFO} VERBATIM)
add_dependencies(isoring_engine isoring_build_info)
target_include_directories(isoring_engine PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

file(GLOB ISORING_NODE_SOURCES CONFIGURE_DEPENDS nodes/*.cpp)
add_library(isoring_nodes OBJECT ${ISORING_NODE_SOURCES})
target_link_libraries(isoring_nodes PUBLIC isoring_engine PRIVATE isoring_warnings)

add_executable(isoring engine/cli/main.cpp engine/cli/process_memory.cpp engine/cli/bench_geodesic.cpp
                       engine/cli/bench_descriptor.cpp)
target_link_libraries(isoring PRIVATE isoring_nodes isoring_engine CLI11::CLI11 isoring_warnings)

if(ISORING_BUILD_TESTS)
  find_package(doctest REQUIRED)
  enable_testing()
  file(GLOB ISORING_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  add_executable(isoring_tests ${ISORING_TEST_SOURCES} examples/scale_node.cpp)
  target_link_libraries(isoring_tests PRIVATE isoring_nodes isoring_engine doctest::doctest isoring_warnings)
  # The command-line tests (signals, kills) run the isoring binary as a child process.
  add_dependencies(isoring_tests isoring)
  target_compile_definitions(isoring_tests PRIVATE ISORING_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                                   ISORING_BINARY="$<TARGET_FILE:isoring>")
  include(doctest)
  doctest_discover_tests(isoring_tests WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()

if(ISORING_FUZZ)
  foreach(target fuzz_mesh_loader fuzz_graph_loader)
    add_executable(${target} tests/fuzz/${target}.cpp)
    target_link_libraries(${target} PRIVATE isoring_nodes isoring_engine isoring_warnings)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
