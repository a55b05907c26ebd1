# Warnings for the project's own targets (not for third-party headers, which are SYSTEM).
# -Wshadow=local is GCC's; clang (the fuzz build) has no such level and takes -Wshadow.
function(dfg_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                                           $<IF:$<CXX_COMPILER_ID:GNU>,-Wshadow=local,-Wshadow>
                                           -Wnon-virtual-dtor -Wno-missing-field-initializers)
endfunction()
