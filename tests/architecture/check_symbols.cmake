# cmake -P script: the firmware archives' undefined symbols (nm -u -C) must not name the heap,
# clocks, threads, I/O or system calls, OS randomness, or libm's transcendental functions.
#
#   -DNM=<nm> -DLIBS=<a.a|b.a|...> [-DLIBM_OBJECTS=<obj.o|...>] [-DALLOC_OBJECTS=<obj.o|...>] [-DEXPECT=<n>]
#
# Rules (docs/architecture.md: no OS, no clocks, I/O or threads; a step never allocates;
# bit-identical results):
#  - heap: operator new/new[], malloc & co., exceptions (they are heap-allocated). Firmware state is
#    static or member storage, so today no object may reference the heap at all, init included.
#    An object that must allocate at init goes in ALLOC_OBJECTS (empty today), by name.
#  - libm (exp, log, sin, atan, pow, ...): not correctly rounded, so not the same bits everywhere;
#    deterministic code uses footfollow/core/detmath.hpp. Allowed only in LIBM_OBJECTS: the
#    double-precision H' reference (test and tool use only, says its header).
#    sqrt is correctly rounded (IEEE 754) and allowed.
# Prints archive:object: symbol (rule) per violation; fails unless the count is EXPECT (default 0).
cmake_minimum_required(VERSION 3.25)
if(NOT DEFINED EXPECT)
  set(EXPECT 0)
endif()
string(REPLACE "|" ";" LIBS "${LIBS}")
string(REPLACE "|" ";" LIBM_OBJECTS "${LIBM_OBJECTS}")
string(REPLACE "|" ";" ALLOC_OBJECTS "${ALLOC_OBJECTS}")

set(rule_heap "^(operator new|operator new\\[\\])|^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|memalign|valloc|pvalloc|strdup|strndup|__cxa_allocate_exception|__cxa_throw)$")
set(rule_clock "^(clock_gettime|clock_getres|gettimeofday|time|clock|timespec_get|nanosleep|clock_nanosleep|usleep|sleep)$|^std::chrono::")
set(rule_thread "^pthread_|^(sem_[a-z_]+|sched_yield|__atomic_[a-z_0-9]+)$|^std::(thread|this_thread|mutex|recursive_mutex|condition_variable|__atomic)")
set(rule_io "^(open|open64|openat|openat64|creat|read|write|pread|pwrite|readv|writev|close|ioctl|fcntl|lseek|mmap|munmap|poll|ppoll|select|socket|connect|bind|listen|accept|send|recv|sendto|recvfrom|epoll_create|epoll_create1|epoll_ctl|epoll_wait|fopen|fopen64|fdopen|fclose|fread|fwrite|fflush|fputs|fputc|fgets|fgetc|puts|putchar|getchar|printf|fprintf|vprintf|vfprintf|dprintf|perror|scanf|fscanf|getenv|setenv|system|syscall|exit|_exit|signal|sigaction|raise|stdout|stderr|stdin)$|^std::(cout|cerr|clog|cin|basic_ostream|basic_istream|basic_ofstream|basic_ifstream|basic_fstream|ios_base)")
set(rule_random "^std::random_device|^(rand|srand|random|srandom|drand48|getrandom|arc4random)$")
set(rule_libm "^(exp|exp2|expm1|log|log2|log10|log1p|pow|sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|asinh|acosh|atanh|cbrt|hypot|erf|erfc|lgamma|tgamma|fma|sincos|fmod|remainder)[fl]?$")
set(rules heap clock thread io random libm)

set(count 0)
set(checked 0)
foreach(lib ${LIBS})
  if(NOT EXISTS "${lib}")
    message(SEND_ERROR "missing archive ${lib} (build it first)")
    math(EXPR count "${count} + 1")
    continue()
  endif()
  execute_process(COMMAND ${NM} -A -u -C ${lib} OUTPUT_VARIABLE out RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${lib}: ${err}")
  endif()
  get_filename_component(libname ${lib} NAME)
  string(REPLACE ";" "\\;" out "${out}")
  string(REPLACE "\n" ";" lines "${out}")
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "^[^:]+:([^:]+):[ \t]+U (.+)$")
      continue()
    endif()
    set(obj "${CMAKE_MATCH_1}")
    set(sym "${CMAKE_MATCH_2}")
    math(EXPR checked "${checked} + 1")
    foreach(r ${rules})
      if(NOT sym MATCHES "${rule_${r}}")
        continue()
      endif()
      if((r STREQUAL "libm" AND obj IN_LIST LIBM_OBJECTS) OR (r STREQUAL "heap" AND obj IN_LIST ALLOC_OBJECTS))
        message(STATUS "allowed: ${libname}:${obj}: ${sym} (${r}, named exception)")
        continue()
      endif()
      message(STATUS "VIOLATION ${libname}:${obj}: ${sym} (${r})")
      math(EXPR count "${count} + 1")
    endforeach()
  endforeach()
endforeach()
message(STATUS "${checked} undefined symbols checked, ${count} violations (expected ${EXPECT})")
if(checked EQUAL 0)
  message(FATAL_ERROR "no undefined symbols read: is ${NM} the right nm?")
endif()
if(NOT count EQUAL EXPECT)
  message(FATAL_ERROR "firmware symbol check failed")
endif()
