# jig_target(<target>): the project's compile settings for its own targets.
# Warnings always on; errors when JIG_WERROR (CI) is set.
function(jig_target target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(JIG_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
