add_subdirectory(app)

# The command line: main's table of commands (dqlcs.cpp) and one file a command (cli/), each
# registered once, by its line of cli/commands.def: its file is built from that line.
file(STRINGS cli/commands.def command_lines REGEX "^DQLCS_COMMAND\\(")
set(command_files)
foreach(line IN LISTS command_lines)
  if(NOT line MATCHES "^DQLCS_COMMAND\\(([a-z_]+), *([a-z_]+)\\)$")
    message(FATAL_ERROR "tools/cli/commands.def: '${line}' is not DQLCS_COMMAND(name, file)")
  endif()
  list(APPEND command_files cli/${CMAKE_MATCH_2}.cpp)
endforeach()
list(REMOVE_DUPLICATES command_files)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS cli/commands.def)
add_executable(dqlcs dqlcs.cpp cli/usage.cpp cli/scenarios.cpp cli/progress.cpp ${command_files})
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
