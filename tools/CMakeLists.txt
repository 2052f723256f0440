add_subdirectory(app)

# The command line: main's table of commands (dqlcs.cpp) and one file a command (cli/).
add_executable(dqlcs dqlcs.cpp cli/usage.cpp cli/scenarios.cpp cli/progress.cpp
  cli/run.cpp cli/check.cpp cli/draw.cpp cli/schema.cpp cli/replay.cpp cli/rules.cpp cli/timing.cpp cli/sweep.cpp cli/compare.cpp cli/tune.cpp cli/benchmark.cpp cli/report.cpp cli/calibrate.cpp)
target_include_directories(dqlcs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dqlcs PRIVATE dqlcs::app CLI11::CLI11 fmt::fmt dqlcs_warnings dqlcs_determinism dqlcs_codegen)

if(DQLCS_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(dqlcs_bench bench/scheduler_bench.cpp)
    target_link_libraries(dqlcs_bench PRIVATE dqlcs::app benchmark::benchmark dqlcs_warnings dqlcs_determinism dqlcs_codegen)
    target_compile_definitions(dqlcs_bench PRIVATE DQLCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  else()
    message(STATUS "Google Benchmark not found: dqlcs_bench is not built (tools/setup.sh installs it)")
  endif()
endif()

# The hold pattern against the SystemC kernel (Debian: libsystemc-dev), when it is installed.
find_path(SYSTEMC_INCLUDE_DIR systemc.h)
find_library(SYSTEMC_LIBRARY systemc)
if(DQLCS_BUILD_BENCHMARKS AND SYSTEMC_INCLUDE_DIR AND SYSTEMC_LIBRARY)
  add_executable(dqlcs_bench_systemc bench/hold_vs_systemc.cpp)
  target_include_directories(dqlcs_bench_systemc SYSTEM PRIVATE ${SYSTEMC_INCLUDE_DIR})
  # Debian builds SystemC 2.3 as C++17; its headers must see the same standard version.
  target_compile_definitions(dqlcs_bench_systemc PRIVATE SC_CPLUSPLUS=201703L)
  target_link_libraries(dqlcs_bench_systemc PRIVATE dqlcs::core ${SYSTEMC_LIBRARY} dqlcs_warnings dqlcs_determinism dqlcs_codegen)
endif()
