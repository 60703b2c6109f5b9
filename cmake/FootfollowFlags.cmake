# Compiler flags shared by every target.
#
# Determinism: the firmware must give bit-identical results on x86-64 and arm64 for the same inputs
# and seed. GCC contracts a*b+c into FMA by default on arm64 (-ffp-contract=fast), which changes
# rounding; we forbid it everywhere. No -ffast-math, ever. libm is avoided in firmware/ hot paths
# (see firmware/include/footfollow/core/detmath.hpp).
add_library(ff_flags INTERFACE)
add_library(footfollow::flags ALIAS ff_flags)
target_compile_options(ff_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -ffp-contract=off -fno-fast-math)

option(FF_WERROR "Treat warnings as errors" OFF)
if(FF_WERROR)
  target_compile_options(ff_flags INTERFACE -Werror)
endif()

option(FF_SANITIZE "Build with ASan+UBSan (host debug)" OFF)
set(FF_SANITIZER_FLAGS -fsanitize=address,undefined)
if(FF_SANITIZE)
  target_compile_options(ff_flags INTERFACE ${FF_SANITIZER_FLAGS} -fno-omit-frame-pointer)
  target_link_options(ff_flags INTERFACE ${FF_SANITIZER_FLAGS})
endif()
# Build-time only: never installed or exported (the firmware modules link it through
# $<BUILD_INTERFACE:>; what their users need, -ffp-contract=off, they carry themselves).
