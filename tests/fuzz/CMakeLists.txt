# libFuzzer targets (PCCBF_FUZZ=ON, clang): tests/fuzz/NAME_fuzz.cpp -> pccbf_fuzz_NAME, with
# AddressSanitizer and UndefinedBehaviorSanitizer. scripts/fuzz builds them and runs each on its
# seed corpus, tests/fuzz/corpus/NAME/.
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${name})
  set(target pccbf_fuzz_${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE pccbf_samples pccbf_analysis pccbf_replay)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  pccbf_warnings(${target})
endforeach()

# The seed corpora's writer (scripts/fuzz --write-seeds): not a fuzz target.
add_executable(pccbf_fuzz_write_seeds ${CMAKE_CURRENT_SOURCE_DIR}/write_seeds.cpp)
target_link_libraries(pccbf_fuzz_write_seeds PRIVATE pccbf_samples pccbf_analysis pccbf_replay)
pccbf_warnings(pccbf_fuzz_write_seeds)
