find_package(benchmark 1.7 REQUIRED)
# One benchmark executable per file: tests/bench/bench_<what>.cpp -> bench_<what>.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src IN LISTS bench_srcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${CAMNET_MODULES} benchmark::benchmark_main Ceres::ceres
                                        ${OpenCV_LIBS} apriltag::apriltag apriltag::apriltag-utils
                                        yaml-cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE CAMNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
