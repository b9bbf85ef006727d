file(GLOB_RECURSE app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wingrock/*.cpp)
list(FILTER app_sources EXCLUDE REGEX ".*/main\\.cpp$")
# The command implementations are a library so tests can call them in-process.
add_library(wingrock_cli STATIC ${app_sources})
target_include_directories(wingrock_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wingrock_cli PUBLIC wingrock::rom wingrock::dynamics wingrock::datasets wingrock::identification
  wingrock::fullorder CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE tomlplusplus::tomlplusplus MPI::MPI_CXX)
target_compile_definitions(wingrock_cli PUBLIC
  WINGROCK_VERSION="${PROJECT_VERSION}"
  WINGROCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WINGROCK_PYTHON="${WINGROCK_PYTHON}")
target_compile_options(wingrock_cli PRIVATE -Wall -Wextra -Wpedantic)
add_executable(wingrock wingrock/main.cpp)
target_link_libraries(wingrock PRIVATE wingrock_cli)
set_target_properties(wingrock PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
