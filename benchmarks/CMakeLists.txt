# Google Benchmark programs, one per file benchmarks/*_benchmark.cpp. Not part of ctest.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
list(FILTER sources EXCLUDE REGEX "/overset_benchmark\\.cpp$")  # below: needs the full-order library only
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE wingrock_cli wingrock::fullorder OpenMP::OpenMP_CXX benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE WINGROCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()

# The overset assembly benchmark links the full-order library alone (no CLI), so it builds without apps/.
add_executable(overset_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/overset_benchmark.cpp)
target_link_libraries(overset_benchmark PRIVATE wingrock::fullorder OpenMP::OpenMP_CXX benchmark::benchmark)
set_target_properties(overset_benchmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The TMR flat plate as an OpenFOAM polyMesh, for scripts/openfoam-flatplate.sh (not a benchmark).
add_executable(export_openfoam_mesh ${CMAKE_CURRENT_SOURCE_DIR}/export_openfoam_mesh.cpp)
target_link_libraries(export_openfoam_mesh PRIVATE wingrock::fullorder)
set_target_properties(export_openfoam_mesh PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The meshes of the OpenFOAM overset roll reference (near-body grid, background, single grid) as polyMeshes,
# for scripts/openfoam-overset-roll.sh (not a benchmark).
add_executable(export_overset_roll_meshes ${PROJECT_SOURCE_DIR}/scripts/openfoam-overset-roll/export_meshes.cpp)
target_link_libraries(export_overset_roll_meshes PRIVATE wingrock::fullorder)
set_target_properties(export_overset_roll_meshes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
