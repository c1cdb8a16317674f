cmake_minimum_required(VERSION 3.20)
project(isoring VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Options default to "am I the top-level project", as libigl does.
set(ISORING_TOP_LEVEL OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(ISORING_TOP_LEVEL ON)
endif()
option(ISORING_BUILD_TESTS "Build the doctest suite" ${ISORING_TOP_LEVEL})
option(ISORING_WITH_CGAL "Exact geodesics through CGAL (GPL: see README)" ON)
option(ISORING_WITH_SPECTRA "Lanczos eigen solver through Spectra" ON)
option(ISORING_WITH_PICTURES "Offscreen pictures of the matches and descriptors (OSMesa, libpng)" ON)
option(ISORING_WITH_PYTHON "The Python module (pybind11, numpy)" ON)
option(ISORING_WITH_MPI "Sweeps over many processes and hosts under mpirun (OpenMPI: libopenmpi-dev)" ON)
option(ISORING_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISORING_TSAN "Build with ThreadSanitizer" OFF)
option(ISORING_FUZZ "Build the libFuzzer targets (clang), with ASan and UBSan throughout" OFF)
# The dense kernels (Lanczos re-orthogonalization, spectral nearest neighbours) run about twice as fast
# with the building processor's vector units (AVX2/AVX-512 and FMA). Only isoring's own targets get it,
# and only when isoring is the top-level project; turn off for a portable binary.
option(ISORING_NATIVE "Tune for the building machine's processor (-march=native)" ${ISORING_TOP_LEVEL})

set(CMAKE_CXX_EXTENSIONS OFF)
if(ISORING_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# One set of objects makes the shared library, the command line, the tests and the Python module.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(ISORING_TOP_LEVEL)
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  endif()
endif()

find_package(TBB REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# The k-d tree of the dense maps' nearest neighbours (header only).
find_package(nanoflann REQUIRED)

set(ISORING_HAVE_PICTURES OFF)
if(ISORING_WITH_PICTURES)
  # Pictures render offscreen through Mesa's OSMesa (software OpenGL: no display, no GPU).
  find_package(PNG QUIET)
  find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
  find_library(OSMESA_LIBRARY OSMesa)
  if(PNG_FOUND AND OSMESA_INCLUDE_DIR AND OSMESA_LIBRARY)
    set(ISORING_HAVE_PICTURES ON)
  else()
    message(STATUS "OSMesa or libpng not found (libosmesa6-dev, libpng-dev): isoring is built without pictures; "
                   "the picture nodes write no PNG and say so")
  endif()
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

# MPI reaches only the command line (engine/cli/mpi_sweep.cpp): the library and the Python module stay
# free of it.
set(ISORING_HAVE_MPI OFF)
if(ISORING_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)  # the C API, through the C++ compiler
  if(MPI_CXX_FOUND)
    set(ISORING_HAVE_MPI ON)
  else()
    message(STATUS "MPI not found (libopenmpi-dev openmpi-bin): isoring sweep runs in one process only")
  endif()
endif()

# Flags for isoring's own targets only (never passed on to a project that links isoring).
add_library(isoring_internal INTERFACE)
target_compile_options(isoring_internal INTERFACE -Wall -Wextra)
if(ISORING_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native ISORING_COMPILER_HAS_MARCH_NATIVE)
  if(ISORING_COMPILER_HAS_MARCH_NATIVE)
    target_compile_options(isoring_internal INTERFACE -march=native)
    # GCC 12 warns falsely inside its own AVX-512 headers (GCC bug 105593, fixed in 13).
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(isoring_internal INTERFACE -Wno-maybe-uninitialized)
    endif()
  endif()
endif()
if(ISORING_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ISORING_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  # Coverage instrumentation everywhere; the fuzzer's main only in the fuzz targets.
  target_compile_options(isoring_internal INTERFACE -fsanitize=fuzzer-no-link)
  set(ISORING_SANITIZE ON)
endif()
if(ISORING_SANITIZE)
  # Stop at the first report, so a test run under the sanitizers fails on it.
  target_compile_options(isoring_internal INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                                                    -fno-omit-frame-pointer)
  target_link_options(isoring_internal INTERFACE -fsanitize=address,undefined)
endif()
if(ISORING_TSAN)
  target_compile_options(isoring_internal INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(isoring_internal INTERFACE -fsanitize=thread)
endif()

# What compiling against isoring's headers needs, inside the build and once installed. Eigen's heap
# alignment is pinned, so code built with other vector flags than isoring's (a consumer without
# -march=native) allocates and frees Eigen matrices the same way (Eigen's EIGEN_MAX_ALIGN_BYTES).
add_library(isoring_interface INTERFACE)
target_compile_features(isoring_interface INTERFACE cxx_std_20)
target_include_directories(isoring_interface INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isoring>)
target_link_libraries(isoring_interface INTERFACE Eigen3::Eigen TBB::tbb OpenMeshCore OpenMeshTools fmt::fmt
                                                  yaml-cpp nlohmann_json::nlohmann_json nanoflann::nanoflann)
target_compile_definitions(isoring_interface INTERFACE EIGEN_MAX_ALIGN_BYTES=64 ISORING_VERSION="${PROJECT_VERSION}")
foreach(feature CGAL SPECTRA PICTURES)
  if(ISORING_HAVE_${feature})
    target_compile_definitions(isoring_interface INTERFACE ISORING_HAVE_${feature}=1)
  endif()
endforeach()

# Algorithms: plain functions on plain data, no YAML, no engine.
file(GLOB_RECURSE ISORING_ALGORITHM_SOURCES CONFIGURE_DEPENDS algorithms/*.cpp)
list(FILTER ISORING_ALGORITHM_SOURCES EXCLUDE REGEX "(geodesic_exact|render/render|render/image|render/osmesa_api)\\.cpp$")
add_library(isoring_algorithms OBJECT ${ISORING_ALGORITHM_SOURCES})
target_link_libraries(isoring_algorithms PUBLIC isoring_interface PRIVATE isoring_internal)
if(ISORING_HAVE_PICTURES)
  target_sources(isoring_algorithms PRIVATE algorithms/render/render.cpp algorithms/render/image.cpp
                                            algorithms/render/osmesa_api.cpp)
  target_link_libraries(isoring_algorithms PRIVATE PNG::PNG)
  target_include_directories(isoring_algorithms PRIVATE ${OSMESA_INCLUDE_DIR})
  # Opened at the first picture (algorithms/render/osmesa_api.h), not linked: the file found here first.
  get_filename_component(ISORING_OSMESA_REALPATH "${OSMESA_LIBRARY}" REALPATH)
  target_compile_definitions(isoring_algorithms PRIVATE ISORING_OSMESA_LIBRARY="${ISORING_OSMESA_REALPATH}")
endif()
if(ISORING_HAVE_CGAL)
  target_sources(isoring_algorithms PRIVATE algorithms/geodesic/geodesic_exact.cpp)
  target_link_libraries(isoring_algorithms PRIVATE CGAL::CGAL)
endif()
if(ISORING_HAVE_SPECTRA)
  target_include_directories(isoring_algorithms PRIVATE ${SPECTRA_INCLUDE_DIR})
endif()

# Engine and nodes: the generic core, then isoring's node types (registered from static initializers,
# so every object file is linked and no registration is dropped).
file(GLOB ISORING_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.cpp)
add_library(isoring_engine OBJECT ${ISORING_ENGINE_SOURCES})
target_link_libraries(isoring_engine PUBLIC isoring_interface PRIVATE isoring_internal)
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
target_link_libraries(isoring_nodes PUBLIC isoring_interface PRIVATE isoring_internal)
# Reports: the HTML reports and tables over run and sweep folders, above the engine, which they
# install into it (reports/install.cpp).
file(GLOB ISORING_REPORT_SOURCES CONFIGURE_DEPENDS reports/*.cpp)
add_library(isoring_reports OBJECT ${ISORING_REPORT_SOURCES})
target_link_libraries(isoring_reports PUBLIC isoring_interface PRIVATE isoring_internal)

# The library: every object above and the front door (include/isoring/isoring.h), as libisoring.so.
add_library(isoring_library SHARED api/isoring.cpp)
add_library(isoring::isoring ALIAS isoring_library)
set_target_properties(isoring_library PROPERTIES OUTPUT_NAME isoring EXPORT_NAME isoring
                                                 VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(isoring_library PUBLIC isoring_interface
                                      PRIVATE isoring_algorithms isoring_engine isoring_nodes isoring_reports
                                              isoring_internal)
if(ISORING_HAVE_PICTURES)
  target_link_libraries(isoring_library PRIVATE PNG::PNG ${CMAKE_DL_LIBS})
endif()
if(ISORING_HAVE_CGAL)
  target_link_libraries(isoring_library PRIVATE CGAL::CGAL)
endif()

add_executable(isoring engine/cli/main.cpp engine/cli/process_memory.cpp engine/cli/bench_geodesic.cpp
                       engine/cli/bench_descriptor.cpp engine/cli/mpi_sweep.cpp)
target_link_libraries(isoring PRIVATE isoring_library CLI11::CLI11 isoring_internal)
if(ISORING_HAVE_MPI)
  target_link_libraries(isoring PRIVATE MPI::MPI_CXX)
  target_compile_definitions(isoring PRIVATE ISORING_HAVE_MPI=1)
endif()
set_target_properties(isoring PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# The Python module: BUILD/python/isoring (PYTHONPATH=BUILD/python), installed beside the library.
set(ISORING_HAVE_PYTHON OFF)
if(ISORING_WITH_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE ISORING_NUMPY_MISSING
                    OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(pybind11_FOUND AND NOT ISORING_NUMPY_MISSING)
    set(ISORING_HAVE_PYTHON ON)
  else()
    message(STATUS "pybind11 or numpy not found (pybind11-dev, python3-numpy): the Python module is left out")
  endif()
endif()
if(ISORING_HAVE_PYTHON)
  set(ISORING_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/isoring)
  # NO_EXTRAS: no link-time optimization of the module (it is a thin layer over libisoring; LTO only adds link time).
  pybind11_add_module(isoring_python NO_EXTRAS python/isoring_module.cpp)
  target_link_libraries(isoring_python PRIVATE isoring_library isoring_internal)
  set(ISORING_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
      CACHE STRING "Where cmake --install puts the isoring Python package, under the prefix")
  file(RELATIVE_PATH ISORING_PYTHON_TO_LIB "/${ISORING_PYTHON_INSTALL_DIR}/isoring" "/${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(isoring_python PROPERTIES OUTPUT_NAME _isoring LIBRARY_OUTPUT_DIRECTORY ${ISORING_PYTHON_DIR}
                                                  INSTALL_RPATH "$ORIGIN/${ISORING_PYTHON_TO_LIB}")
  configure_file(python/isoring/__init__.py ${ISORING_PYTHON_DIR}/__init__.py COPYONLY)
  install(TARGETS isoring_python LIBRARY DESTINATION ${ISORING_PYTHON_INSTALL_DIR}/isoring)
  install(FILES python/isoring/__init__.py DESTINATION ${ISORING_PYTHON_INSTALL_DIR}/isoring)
endif()

# Install: the library, its headers under include/isoring/, the command line, the graphs and a CMake
# package (find_package(isoring) then isoring::isoring).
install(TARGETS isoring_library isoring_interface EXPORT isoringTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS isoring RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/isoring/isoring.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isoring)
foreach(layer algorithms engine nodes reports)
  install(DIRECTORY ${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isoring/${layer}
          FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE)
endforeach()
install(DIRECTORY graphs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/isoring/graphs)
set(ISORING_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/isoring)
install(EXPORT isoringTargets NAMESPACE isoring:: DESTINATION ${ISORING_CMAKE_DIR})
configure_package_config_file(cmake/isoringConfig.cmake.in ${CMAKE_BINARY_DIR}/isoringConfig.cmake
                              INSTALL_DESTINATION ${ISORING_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/isoringConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/isoringConfig.cmake ${CMAKE_BINARY_DIR}/isoringConfigVersion.cmake
        DESTINATION ${ISORING_CMAKE_DIR})

if(ISORING_BUILD_TESTS)
  find_package(doctest REQUIRED)
  enable_testing()
  file(GLOB ISORING_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  # A subset of the test files (names without .cpp; tests/main.cpp always), so the sanitizer build
  # compiles only the fast set it runs (scripts/sanitize.sh --fast). Empty: every file.
  set(ISORING_TEST_FILES "" CACHE STRING "test files to build into isoring_tests, e.g. test_cli;test_sweep (empty: all)")
  if(ISORING_TEST_FILES)
    set(ISORING_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tests/main.cpp)
    foreach(name ${ISORING_TEST_FILES})
      if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${name}.cpp)
        message(FATAL_ERROR "ISORING_TEST_FILES names tests/${name}.cpp, which does not exist")
      endif()
      list(APPEND ISORING_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tests/${name}.cpp)
    endforeach()
  endif()
  add_executable(isoring_tests ${ISORING_TEST_SOURCES} examples/scale_node.cpp)
  target_link_libraries(isoring_tests PRIVATE isoring_library doctest::doctest isoring_internal)
  # The command-line tests (signals, kills) run the isoring binary as a child process.
  add_dependencies(isoring_tests isoring)
  if(ISORING_HAVE_MPI)  # the MPI sweep tests start it under mpirun; without MPI they say they are skipped
    target_compile_definitions(isoring_tests PRIVATE ISORING_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  target_compile_definitions(isoring_tests PRIVATE ISORING_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                                   ISORING_BINARY="$<TARGET_FILE:isoring>")
  include(doctest)
  doctest_discover_tests(isoring_tests WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # The examples, one feature a file, each built and run as a test (not in a subset build).
  if(NOT ISORING_TEST_FILES)
    foreach(example custom_node_in_graph sweep_from_code)
      add_executable(example_${example} examples/${example}.cpp)
      target_link_libraries(example_${example} PRIVATE isoring_library isoring_internal)
    endforeach()
    add_test(NAME example_custom_node_in_graph COMMAND example_custom_node_in_graph)
    set_tests_properties(example_custom_node_in_graph PROPERTIES PASS_REGULAR_EXPRESSION "largest difference after translating")
    add_test(NAME example_sweep_from_code COMMAND example_sweep_from_code ${CMAKE_BINARY_DIR}/example-sweep)
    set_tests_properties(example_sweep_from_code PROPERTIES PASS_REGULAR_EXPRESSION "4 ok, 0 failed")
  endif()
  # Installs into a scratch prefix, then builds and runs examples/consumer against it.
  add_test(NAME install_and_consume
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                   -DPREFIX=${CMAKE_BINARY_DIR}/install-test -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_and_consume.cmake)
  # The scripts that write graphs need only the interpreter, not the module.
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND)
    add_test(NAME graph_scripts COMMAND ${Python3_EXECUTABLE} -m unittest -v tests/python/test_graph_scripts.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(graph_scripts PROPERTIES ENVIRONMENT "ISORING_BINARY=$<TARGET_FILE:isoring>")
  endif()
  if(ISORING_HAVE_PYTHON)
    add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m unittest -v tests/python/test_isoring.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(python_module PROPERTIES
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;ISORING_BINARY=$<TARGET_FILE:isoring>")
  endif()
endif()

if(ISORING_FUZZ)
  foreach(target fuzz_mesh_loader fuzz_graph_loader)
    add_executable(${target} tests/fuzz/${target}.cpp)
    target_link_libraries(${target} PRIVATE isoring_library isoring_internal)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
