file(GLOB camnet_cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/camnet/*.cpp)
add_executable(camnet ${camnet_cli_srcs})
target_link_libraries(camnet PRIVATE ${CAMNET_MODULES} CLI11::CLI11 spdlog::spdlog Ceres::ceres
                                     ${OpenCV_LIBS} apriltag::apriltag yaml-cpp
                                     nlohmann_json::nlohmann_json)
target_include_directories(camnet PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# CLI11 is header-only and slow to parse: one precompiled header for all subcommands.
target_precompile_headers(camnet PRIVATE <CLI/CLI.hpp>)
set_target_properties(camnet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(camnet PRIVATE
  CAMNET_VERSION_STRING="${PROJECT_VERSION}"
  CAMNET_APRILTAG_VERSION="${apriltag_VERSION}"
  CAMNET_YAMLCPP_VERSION="${yaml-cpp_VERSION}")
