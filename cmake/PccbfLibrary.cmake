# Helpers that keep the per-folder targets uniform.

function(pccbf_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# pccbf_library(<folder> DEPS <libs...>): a static library pccbf_<folder> from every .cpp under
# <folder>/, with the repository root as the include root (#include "replay/bag_info.hpp").
function(pccbf_library folder)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.cpp)
  set(target pccbf_${folder})
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS})
    pccbf_warnings(${target})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
endfunction()
