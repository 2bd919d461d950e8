# libFuzzer targets, one per parser (docs/reliability.md, Fuzzing). Built only with
# CAMNET_FUZZ=ON under clang (the asan preset); `make fuzz` runs each for a set time.
# tests/fuzz/fuzz_<name>.cpp -> fuzz_<name>, its seeds in tests/fuzz/corpus/<name>/.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
list(REMOVE_ITEM fuzz_srcs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_support.cpp)
add_library(camnet_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(camnet_fuzz_support PUBLIC camnet_io)
target_include_directories(camnet_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR}/tests
                                                      ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(camnet_fuzz_support PUBLIC CAMNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_custom_target(fuzz_targets)
# The module each target's parser lives in (default camnet_io): a target links only that, so
# the file-format targets build without the estimators.
set(fuzz_libs_target_yaml camnet_target)
set(fuzz_libs_detector_yaml camnet_detection)
set(fuzz_libs_image_detect camnet_detection)
set(fuzz_libs_scenario_yaml camnet_sim)
set(fuzz_libs_session_setup_yaml camnet_pipeline)
set(fuzz_libs_mapping_yaml camnet_pipeline camnet_calib)
foreach(src IN LISTS fuzz_srcs)
  get_filename_component(target ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${target})
  add_executable(${target} ${src})
  set(libs camnet_io)
  if(DEFINED fuzz_libs_${name})
    set(libs ${fuzz_libs_${name}})
  endif()
  target_link_libraries(${target} PRIVATE camnet_fuzz_support ${libs} ${OpenCV_LIBS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(fuzz_targets ${target})
  # Every seed (and every regression input) once through the target under ASan + UBSan.
  add_test(NAME FuzzCorpus.${name}
           COMMAND ${target} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
endforeach()
