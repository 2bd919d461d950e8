include(GoogleTest)

# The modules a test folder's tests use beyond the module of the same name (a folder named for
# no module, like estimation, lists them all).
set(CAMNET_TEST_EXTRA_sim detection)
set(CAMNET_TEST_EXTRA_calib sim detection)
set(CAMNET_TEST_EXTRA_estimation ekf smoother sim calib)
set(CAMNET_TEST_EXTRA_explore experiment sim)
set(CAMNET_TEST_EXTRA_eval sim calib pipeline)
set(CAMNET_TEST_EXTRA_pipeline sim eval)
set(CAMNET_TEST_EXTRA_world config)
set(CAMNET_TEST_EXTRA_experiment sim)
set(CAMNET_TEST_EXTRA_apps io)

# One test executable per module folder: tests/<module>/*.cpp -> test_<module>.
file(GLOB test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS test_dirs)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} OR dir STREQUAL "bench" OR
     dir STREQUAL "link" OR dir STREQUAL "fuzz")
    continue()
  endif()
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    continue()
  endif()
  string(REPLACE "/" "_" name ${dir})
  add_executable(test_${name} ${srcs})
  # Link only the module under test (its dependencies come with it) plus the
  # extra modules a test folder names, so one module's build never waits on another's.
  set(mods "")
  foreach(m IN ITEMS ${name} ${CAMNET_TEST_EXTRA_${name}})
    if(TARGET camnet_${m})
      list(APPEND mods camnet_${m})
    endif()
  endforeach()
  target_link_libraries(test_${name} PRIVATE ${mods} GTest::gtest_main GTest::gmock
                                             Ceres::ceres ${OpenCV_LIBS} apriltag::apriltag
                                             apriltag::apriltag-utils yaml-cpp
                                             nlohmann_json::nlohmann_json)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${name} PRIVATE
    CAMNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CAMNET_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(name STREQUAL "apps")
    # End-to-end tests run the camnet executable itself.
    add_dependencies(test_apps camnet)
  endif()
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "CAMNET_BIN=${PROJECT_BINARY_DIR}/bin/camnet")
endforeach()

# A program that uses only the EKF links no Ceres, OpenCV or AprilTag (docs/design.md): built
# against camnet_ekf alone, then its libraries and symbols checked.
add_executable(ekf_only_program link/ekf_only_main.cpp)
target_link_libraries(ekf_only_program PRIVATE camnet_ekf)
add_test(NAME EkfOnlyProgramLinksNoCeresOpenCvOrAprilTag
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link/check_ekf_only.sh $<TARGET_FILE:ekf_only_program>)

# The explorer plans from what a robot knows: it links no simulator (docs/exploration.md).
add_executable(explore_only_program link/explore_only_main.cpp)
target_link_libraries(explore_only_program PRIVATE camnet_explore)
add_test(NAME ExplorerLinksNoSimulator
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link/check_no_simulator.sh
                 $<TARGET_FILE:explore_only_program>)

if(CAMNET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
