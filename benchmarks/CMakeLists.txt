# Google Benchmark programs: benchmarks/<name>_benchmark.cpp -> pccbf_<name>_benchmark.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(pccbf_${name} ${source})
  target_link_libraries(pccbf_${name} PRIVATE pccbf_analysis pccbf_samples benchmark::benchmark)
  pccbf_warnings(pccbf_${name})
endforeach()
