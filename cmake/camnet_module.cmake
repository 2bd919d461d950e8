# One static library per domain module: sources are src/<name>/**/*.cpp,
# public headers include/camnet/<name>/. A module with no sources yet is
# skipped, so the list in the top-level CMakeLists can name the whole plan.
set(CAMNET_MODULES "" CACHE INTERNAL "")

function(camnet_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  set(target camnet_${name})
  add_library(${target} STATIC ${srcs})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                               ${PROJECT_BINARY_DIR}/include
                                        PRIVATE ${PROJECT_SOURCE_DIR}/src)
  set(pub "")
  foreach(dep IN LISTS ARG_PUBLIC_DEPS)
    if(TARGET ${dep} OR NOT dep MATCHES "^camnet_")
      list(APPEND pub ${dep})
    endif()
  endforeach()
  set(priv "")
  foreach(dep IN LISTS ARG_PRIVATE_DEPS)
    if(TARGET ${dep} OR NOT dep MATCHES "^camnet_")
      list(APPEND priv ${dep})
    endif()
  endforeach()
  target_link_libraries(${target} PUBLIC ${pub} PRIVATE ${priv})
  set_property(TARGET ${target} PROPERTY POSITION_INDEPENDENT_CODE ON)
  set(CAMNET_MODULES ${CAMNET_MODULES} ${target} CACHE INTERNAL "")
endfunction()
