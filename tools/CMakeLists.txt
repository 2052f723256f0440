# The application layer: what `dqlcs` does, as a library the tests link too.
add_library(dqlcs_app app/run.cpp app/svg.cpp app/timing.cpp)
add_library(dqlcs::app ALIAS dqlcs_app)
target_include_directories(dqlcs_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dqlcs_app PUBLIC dqlcs::dsl PRIVATE dqlcs_warnings)

add_executable(dqlcs dqlcs.cpp)
target_link_libraries(dqlcs PRIVATE dqlcs::app CLI11::CLI11 dqlcs_warnings)

if(DQLCS_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(dqlcs_bench bench/scheduler_bench.cpp)
    target_link_libraries(dqlcs_bench PRIVATE dqlcs::app benchmark::benchmark dqlcs_warnings)
    target_compile_definitions(dqlcs_bench PRIVATE DQLCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  else()
    message(STATUS "Google Benchmark not found: dqlcs_bench is not built (tools/setup.sh installs it)")
  endif()
endif()
