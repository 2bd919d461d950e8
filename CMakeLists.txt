cmake_minimum_required(VERSION 3.20)
project(camnet VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAMNET_BUILD_TESTS "Build the unit tests" ON)
option(CAMNET_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(CAMNET_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
# libFuzzer targets for every parser (tests/fuzz, docs/reliability.md): clang only. Everything
# is compiled with libFuzzer's coverage instrumentation; only the fuzz targets link libFuzzer.
option(CAMNET_FUZZ "Build the libFuzzer targets (clang)" OFF)

# A unity build compiles each target's sources in batches of 8 as one translation unit, so the
# heavy headers (Eigen, Ceres, gtest, CLI11) are parsed and their templates instantiated once per
# batch instead of once per file (docs/performance.md, "Build time"). File-local names must
# therefore be unique within a target. OFF suits edit-compile loops: a change then recompiles
# one file, not its batch.
option(CAMNET_UNITY_BUILD "Compile sources in batches (unity build)" ON)
if(CAMNET_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

add_compile_options(-Wall -Wextra)
# A compiler cache when there is one (the build works the same without it).
find_program(CAMNET_CCACHE ccache)
if(CAMNET_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CAMNET_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${CAMNET_CCACHE})
endif()
if(CAMNET_SANITIZE)
  # UBSan findings are fatal (-fno-sanitize-recover): a finding fails the test that hit it
  # instead of scrolling past in its log.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(CAMNET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CAMNET_FUZZ needs clang (cmake --preset asan, or "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d imgcodecs)
find_package(apriltag 3.3 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(spdlog 1.10 REQUIRED)
find_package(Threads REQUIRED)

include(cmake/camnet_module.cmake)

# Modules in dependency order: a module may only use the ones above it (docs/design.md draws
# the graph). camnet_module(<name> [DIR <dir>] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
camnet_module(geometry PUBLIC_DEPS Eigen3::Eigen)
camnet_module(core PUBLIC_DEPS camnet_geometry)
camnet_module(config PRIVATE_DEPS yaml-cpp)
camnet_module(odometry PUBLIC_DEPS camnet_geometry camnet_core PRIVATE_DEPS camnet_config)
camnet_module(camera PUBLIC_DEPS camnet_geometry camnet_core)
camnet_module(target PUBLIC_DEPS camnet_geometry camnet_config
              PRIVATE_DEPS apriltag::apriltag apriltag::apriltag-utils ${OpenCV_LIBS})
# The environment: floor plans, walls, camera graphs, paths, visibility, where cameras hang.
camnet_module(world PUBLIC_DEPS camnet_camera camnet_target camnet_odometry
              PRIVATE_DEPS camnet_config ${OpenCV_LIBS})
camnet_module(io PUBLIC_DEPS camnet_core camnet_camera camnet_target camnet_odometry
              PRIVATE_DEPS camnet_config yaml-cpp nlohmann_json::nlohmann_json ${OpenCV_LIBS})
camnet_module(detection PUBLIC_DEPS camnet_io
              PRIVATE_DEPS apriltag::apriltag apriltag::apriltag-utils ${OpenCV_LIBS}
                           Threads::Threads)
camnet_module(sim PUBLIC_DEPS camnet_world camnet_io
              PRIVATE_DEPS camnet_config apriltag::apriltag apriltag::apriltag-utils
                           ${OpenCV_LIBS} Threads::Threads)
camnet_module(calib PUBLIC_DEPS camnet_io PRIVATE_DEPS Ceres::ceres ${OpenCV_LIBS})
# The two back-ends behind camnet/estimation/estimator.h. The EKF needs only Eigen: a program
# that filters on the robot links no Ceres, OpenCV or AprilTag (tests/link checks it).
camnet_module(ekf DIR estimation/ekf PUBLIC_DEPS camnet_core camnet_geometry)
camnet_module(smoother DIR estimation/smoother
              PUBLIC_DEPS camnet_ekf camnet_camera camnet_target
              PRIVATE_DEPS Ceres::ceres SuiteSparse::CHOLMOD SuiteSparse::CAMD)
camnet_module(pipeline PUBLIC_DEPS camnet_ekf camnet_smoother camnet_calib camnet_detection
              PRIVATE_DEPS camnet_config camnet_eval Threads::Threads)
camnet_module(eval PUBLIC_DEPS camnet_io PRIVATE_DEPS nlohmann_json::nlohmann_json)
# Where the robot goes next: the exploration strategies and the closed loop. Above world and
# pipeline, never the simulator (tests/link checks it).
camnet_module(explore PUBLIC_DEPS camnet_pipeline camnet_world)
# Comparisons and Monte Carlo studies over seeds (what `camnet compare` / `experiment` report).
camnet_module(experiment PUBLIC_DEPS camnet_explore camnet_pipeline camnet_sim camnet_eval
              PRIVATE_DEPS nlohmann_json::nlohmann_json)

add_subdirectory(apps)

if(CAMNET_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()
if(CAMNET_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
