include(GoogleTest)

add_library(pccbf_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
target_include_directories(pccbf_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(pccbf_test_support PUBLIC
  PCCBF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PCCBF_BINARY_DIR="${PROJECT_BINARY_DIR}"
  PCCBF_BINARY="$<TARGET_FILE:pccbf>")
pccbf_warnings(pccbf_test_support)
target_link_libraries(pccbf_test_support PUBLIC GTest::gtest GTest::gtest_main)

# One test program per source folder: tests/<folder>/*_test.cpp -> pccbf_<folder>_tests.
foreach(folder common replay pipeline render samples analysis cli)
  file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT test_sources)
    continue()
  endif()
  set(target pccbf_${folder}_tests)
  add_executable(${target} ${test_sources})
  target_link_libraries(${target} PRIVATE pccbf_test_support pccbf_analysis pccbf_samples opencv_imgcodecs)
  pccbf_warnings(${target})
  add_dependencies(${target} pccbf)
  gtest_discover_tests(${target} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${folder})
endforeach()
