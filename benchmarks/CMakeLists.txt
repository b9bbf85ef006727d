# Google Benchmark programs, one per file benchmarks/*_benchmark.cpp. Not part of ctest.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE wingrock_cli wingrock::fullorder OpenMP::OpenMP_CXX benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE WINGROCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
