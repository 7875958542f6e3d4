cmake_minimum_required(VERSION 3.22)
project(modelseg VERSION 0.1.0 LANGUAGES CXX)

# modelseg: a benchmark harness for model-based segmentation of point clouds.
# The library is split into one static library per pipeline stage (src/<area>/),
# so each stage and its tests (tests/<area>/) build on their own.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(MODELSEG_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MODELSEG_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Reliability builds (README "Reliability"): AddressSanitizer + UndefinedBehaviorSanitizer for
# everything (scripts/test_sanitize.sh, into build-sanitize/), and libFuzzer targets for the
# file readers (fuzz/, clang only; scripts/fuzz.sh, into build-fuzz/).
option(MODELSEG_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(MODELSEG_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies the sanitizers)" OFF)
# OFF: the fuzz targets without ASan/UBSan, for valgrind, which also checks the libraries ASan
# does not instrument (PCL, assimp; scripts/fuzz_valgrind.sh).
option(MODELSEG_FUZZ_SANITIZE "With MODELSEG_FUZZ: build the fuzz targets with ASan + UBSan" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 2 REQUIRED CONFIG)
# Only the PCL components the project uses. VTK is an optional dependency of pcl_io that
# the project does not use; Debian's VTK config also fails without MPI, so skip it.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search features keypoints
             recognition registration sample_consensus segmentation filters)
find_package(PNG REQUIRED)

# PCL's exported flags and definitions; its include dirs are attached per target below.
add_definitions(${PCL_DEFINITIONS})

add_library(modelseg_options INTERFACE)
target_compile_options(modelseg_options INTERFACE -Wall -Wextra -Wno-unused-parameter
                       $<$<CONFIG:Release>:-O2>)
target_include_directories(modelseg_options INTERFACE ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(modelseg_options INTERFACE MODELSEG_VERSION="${PROJECT_VERSION}")
if(MODELSEG_SANITIZE OR (MODELSEG_FUZZ AND MODELSEG_FUZZ_SANITIZE))
  # Every undefined-behaviour report stops the program, so a test or fuzz run cannot pass over it.
  set(MODELSEG_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(modelseg_options INTERFACE ${MODELSEG_SANITIZER_FLAGS})
  target_link_options(modelseg_options INTERFACE ${MODELSEG_SANITIZER_FLAGS})
endif()
if(MODELSEG_SANITIZE)
  # Eigen stops trusting glibc's 16-byte malloc alignment under AddressSanitizer and then
  # allocates with its own offset scheme (handmade_aligned_malloc), while Debian's PCL, built
  # without ASan, frees Eigen storage with plain free(): an allocation made in our code and freed
  # in libpcl_features (SHOT's reference frame) is then a bad free. Keep the non-sanitized ABI
  # (ASan's malloc returns 16-byte aligned blocks too).
  target_compile_definitions(modelseg_options INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(MODELSEG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MODELSEG_FUZZ needs clang (libFuzzer): CXX=clang++ cmake -DMODELSEG_FUZZ=ON ...")
  endif()
  target_compile_options(modelseg_options INTERFACE -fsanitize=fuzzer-no-link)
  if(NOT MODELSEG_FUZZ_SANITIZE)
    target_compile_options(modelseg_options INTERFACE -gdwarf-4)  # valgrind 3.19 reads no DWARF 5
  endif()
endif()
# The checkout's path reaches one file only (core/source_dir.cpp), so every other object is the
# same in any checkout and ccache shares them between work trees (export CCACHE_BASEDIR).
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/core/source_dir.cpp PROPERTIES
  COMPILE_DEFINITIONS MODELSEG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# modelseg_area(NAME DEPS ...): static library modelseg_NAME from src/NAME/*.cpp.
function(modelseg_area name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT sources)
    set(sources ${CMAKE_SOURCE_DIR}/cmake/empty.cpp)
  endif()
  add_library(modelseg_${name} STATIC ${sources})
  target_link_libraries(modelseg_${name} PUBLIC modelseg_options ${ARG_DEPS})
  target_include_directories(modelseg_${name} SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
endfunction()

find_package(OpenSSL REQUIRED)
modelseg_area(core DEPS Eigen3::Eigen nlohmann_json::nlohmann_json OpenSSL::Crypto ${PCL_COMMON_LIBRARIES})
# Models: meshes, their samples, and Embree 3 ray casting against them (models/raycaster.hpp: the
# scene renderer's depth and shadows, and BOP's VSD in evaluation/).
find_package(embree 3 REQUIRED)
modelseg_area(models DEPS modelseg_core assimp::assimp ${PCL_IO_LIBRARIES} ${PCL_KDTREE_LIBRARIES}
              ${PCL_SEARCH_LIBRARIES} ${PCL_FEATURES_LIBRARIES} GLU embree)
modelseg_area(dataset DEPS modelseg_models ${PCL_IO_LIBRARIES} PNG::PNG)
# Synthesis: the Kinect-like renderer and Bullet rigid bodies (resting poses).
find_package(Bullet REQUIRED)
add_library(modelseg_bullet INTERFACE)
target_include_directories(modelseg_bullet SYSTEM INTERFACE ${BULLET_INCLUDE_DIRS})
target_link_libraries(modelseg_bullet INTERFACE ${BULLET_LIBRARIES})
modelseg_area(synthesis DEPS modelseg_dataset OpenMP::OpenMP_CXX modelseg_bullet ${PCL_KDTREE_LIBRARIES})
modelseg_area(segmentation DEPS modelseg_dataset ${PCL_SEGMENTATION_LIBRARIES} ${PCL_FEATURES_LIBRARIES} ${PCL_IO_LIBRARIES}
              ${PCL_FILTERS_LIBRARIES} OpenMP::OpenMP_CXX)
modelseg_area(recognition DEPS modelseg_models ${PCL_FEATURES_LIBRARIES} ${PCL_KEYPOINTS_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES}
              ${PCL_RECOGNITION_LIBRARIES} ${PCL_REGISTRATION_LIBRARIES} ${PCL_FILTERS_LIBRARIES}
              ${PCL_SEARCH_LIBRARIES} OpenMP::OpenMP_CXX)
# OpenCV's point pair features (opencv_contrib surface_matching) for the ppf method: only
# recognition/ppf_generator.cpp includes OpenCV, so it is a private dependency of that area.
find_package(OpenCV 4 REQUIRED COMPONENTS core surface_matching)
target_link_libraries(modelseg_recognition PRIVATE opencv_core opencv_surface_matching)
modelseg_area(methods DEPS modelseg_recognition modelseg_segmentation modelseg_dataset)
modelseg_area(evaluation DEPS modelseg_dataset ${PCL_KDTREE_LIBRARIES} OpenMP::OpenMP_CXX)
modelseg_area(report DEPS modelseg_evaluation PNG::PNG)
modelseg_area(bench DEPS modelseg_methods modelseg_evaluation modelseg_report modelseg_synthesis)
# Scale: parameter sweeps, shards and their merge, composed of whole benchmark runs.
modelseg_area(scale DEPS modelseg_bench)

# The command-line program.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/apps/*.cpp)
add_executable(modelseg ${app_sources})
target_link_libraries(modelseg PRIVATE modelseg_scale CLI11::CLI11)

if(MODELSEG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One test program per area: tests/<area>/*.cpp -> test_<area>, linked to modelseg_<area>
  # and to the extra libraries listed here (e.g. a renderer to make test scenes).
  set(MODELSEG_TEST_DEPS_recognition modelseg_synthesis modelseg_evaluation)
  set(MODELSEG_TEST_DEPS_methods modelseg_evaluation modelseg_synthesis ${PCL_IO_LIBRARIES})
  set(MODELSEG_TEST_DEPS_evaluation ${PCL_IO_LIBRARIES})
  set(MODELSEG_TEST_DEPS_segmentation modelseg_methods modelseg_evaluation ${PCL_IO_LIBRARIES})
  set(MODELSEG_TEST_DEPS_synthesis "")
  set(MODELSEG_TEST_DEPS_report "")
  set(MODELSEG_TEST_DEPS_bench modelseg_scale)
  file(GLOB test_areas LIST_DIRECTORIES true RELATIVE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/tests/*)
  foreach(area ${test_areas})
    if(IS_DIRECTORY ${CMAKE_SOURCE_DIR}/tests/${area} AND NOT area STREQUAL "data")
      file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${area}/*.cpp)
      if(test_sources)
        add_executable(test_${area} ${test_sources})
        target_link_libraries(test_${area} PRIVATE modelseg_${area} ${MODELSEG_TEST_DEPS_${area}}
                              GTest::gtest GTest::gtest_main)
        target_include_directories(test_${area} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
        gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60
                             PROPERTIES ENVIRONMENT "MODELSEG_BINARY=${CMAKE_BINARY_DIR}/modelseg")
      endif()
    endif()
  endforeach()
  # The study scripts' own logic (tests/scripts/test_*.py, Python's unittest, no sweep run).
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND)
    add_test(NAME Scripts.tune COMMAND ${Python3_EXECUTABLE} -m unittest discover
             -s ${CMAKE_SOURCE_DIR}/tests/scripts -p "test_*.py")
  endif()
endif()

if(MODELSEG_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/benchmarks/*.cpp)
  if(benchmark_FOUND AND bench_sources)
    foreach(src ${bench_sources})
      get_filename_component(bname ${src} NAME_WE)
      add_executable(${bname} ${src})
      target_link_libraries(${bname} PRIVATE modelseg_bench benchmark::benchmark)
    endforeach()
  endif()
endif()

if(MODELSEG_FUZZ)
  # One libFuzzer program per reader: fuzz/fuzz_<reader>.cpp; fuzz_mesh.cpp makes one program per
  # mesh format. They link only the readers (a small library of the source files that read the
  # fuzzed formats), not the areas with PCL's feature and recognition code: a cold build of the
  # fuzz targets then compiles about 20 files instead of about 150 (README "Reliability").
  set(MODELSEG_FUZZ_READER_SOURCES
      dataset/scene_cloud.cpp dataset/scene_io.cpp dataset/cloud_fields.cpp dataset/groundtruth.cpp dataset/png_io.cpp
      dataset/bop_import_json.cpp dataset/bop_io.cpp dataset/bop_ids.cpp dataset/dataset.cpp
      models/catalog.cpp models/mesh_io.cpp models/mesh_check.cpp models/stl_ascii.cpp scale/sweep_grid.cpp
      report/compare.cpp report/comparability.cpp report/records.cpp report/csv.cpp
      evaluation/segmentation_metrics.cpp evaluation/contingency.cpp evaluation/boundary.cpp)
  list(TRANSFORM MODELSEG_FUZZ_READER_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/src/)
  add_library(modelseg_fuzz_readers STATIC ${MODELSEG_FUZZ_READER_SOURCES})
  target_link_libraries(modelseg_fuzz_readers PUBLIC modelseg_core assimp::assimp ${PCL_IO_LIBRARIES} PNG::PNG)
  target_include_directories(modelseg_fuzz_readers SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
  file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/fuzz_*.cpp)
  foreach(src ${fuzz_sources})
    get_filename_component(fname ${src} NAME_WE)
    set(programs ${fname})
    if(fname STREQUAL "fuzz_mesh")
      set(programs fuzz_mesh_ply fuzz_mesh_stl fuzz_mesh_obj)
    endif()
    foreach(prog ${programs})
      add_executable(${prog} ${src})
      if(fname STREQUAL "fuzz_mesh")
        string(REPLACE "fuzz_mesh_" "." ext ${prog})
        target_compile_definitions(${prog} PRIVATE MODELSEG_FUZZ_MESH_EXT="${ext}")
      endif()
      target_link_libraries(${prog} PRIVATE modelseg_fuzz_readers)
      target_link_options(${prog} PRIVATE -fsanitize=fuzzer)
    endforeach()
  endforeach()
endif()
