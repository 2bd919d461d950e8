# One library per domain module: sources are src/<dir>/*.cpp, public headers
# include/camnet/<dir>/ (dir defaults to the module's name). A module without
# sources is header-only (an INTERFACE library).
set(CAMNET_MODULES "" CACHE INTERNAL "")

# camnet_module(<name> [DIR <dir>] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
function(camnet_module name)
  cmake_parse_arguments(ARG "" "DIR" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_DIR)
    set(ARG_DIR ${name})
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${ARG_DIR}/*.cpp)
  set(target camnet_${name})
  if(NOT srcs)
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS})
  else()
    add_library(${target} STATIC ${srcs})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                                 ${PROJECT_BINARY_DIR}/include
                                          PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    set_property(TARGET ${target} PROPERTY POSITION_INDEPENDENT_CODE ON)
  endif()
  set(CAMNET_MODULES ${CAMNET_MODULES} ${target} CACHE INTERNAL "")
endfunction()
