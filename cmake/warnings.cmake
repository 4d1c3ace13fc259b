# Warnings for the project's own targets; errors too when ISOCLOUD_WERROR is on
# (the release and CI builds).
include_guard(GLOBAL)

function(isocloud_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  # g++ 12 at -O3 reports false -Wrestrict overlaps inside std::string's
  # operator+ (GCC bug 105329); the warning says nothing about our code there.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(ISOCLOUD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
