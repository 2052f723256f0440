# The scenario loader under libFuzzer (Debian's clang, libclang-rt-14-dev), with AddressSanitizer
# and UndefinedBehaviorSanitizer. The whole tree is instrumented by the fuzz preset's flags.
add_executable(scenario_fuzz scenario_fuzz.cpp)
target_link_libraries(scenario_fuzz PRIVATE dqlcs::dsl dqlcs_warnings)
target_link_options(scenario_fuzz PRIVATE -fsanitize=fuzzer)
