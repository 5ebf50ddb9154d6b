# Warnings for this project's own targets (dependencies come in as SYSTEM includes).
# -Wnull-dereference is left out: GCC 12 reports it falsely inside libstdc++ and nlohmann-json
# depending on inlining, which would make -Werror builds flaky.
function(jaia_aie_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wcast-align -Wunused -Woverloaded-virtual -Wdouble-promotion -Wformat=2)
  if(JAIA_AIE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
