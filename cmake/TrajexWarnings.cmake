# Warning flags shared by every trajex target: trajex_set_warnings(<target>).
function(trajex_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(TRAJEX_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
