# One place for compiler warnings and sanitizers, applied per target:
#   navbench_target_defaults(<target>)
function(navbench_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(NAVBENCH_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(NAVBENCH_SANITIZE)
  # Applied globally so that every library and test in the build is instrumented alike;
  # mixing instrumented and plain objects hides bugs at the boundary.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
