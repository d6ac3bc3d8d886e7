# Per-target warnings; KRAJINA_WERROR turns them into errors (the ci preset does).
function(krajina_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                                           -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(KRAJINA_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
