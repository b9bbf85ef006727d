include(GoogleTest)
# One test program per test file tests/<module>/<unit>_test.cpp (the tree mirrors the sources), named
# <module>_<unit>_test and labelled with the module, so a unit links only what it uses.
function(wingrock_module_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  foreach(source ${sources})
    get_filename_component(unit ${source} NAME_WE)
    set(target ${module}_${unit})
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest_main)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${target} PRIVATE
      WINGROCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      WINGROCK_BINARY_DIR="${PROJECT_BINARY_DIR}"
      WINGROCK_EXECUTABLE="${PROJECT_BINARY_DIR}/bin/wingrock")
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
  endforeach()
endfunction()

wingrock_module_tests(rom wingrock::rom)
wingrock_module_tests(dynamics wingrock::dynamics)
wingrock_module_tests(datasets wingrock::datasets)
wingrock_module_tests(identification wingrock::identification)
wingrock_module_tests(fullorder wingrock::fullorder)
wingrock_module_tests(apps wingrock_cli)
wingrock_module_tests(auto wingrock_cli)
# The campaign tests start the program itself (kill -9, mpirun).
add_dependencies(apps_campaign_command_test wingrock)
add_dependencies(apps_adaptive_campaign_test wingrock)
