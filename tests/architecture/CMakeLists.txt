# The build enforces the architecture (docs/architecture.md). Host ctests:
#   architecture.firmware_includes  firmware/ includes no OS, clock, thread, I/O or OpenCV header
#   architecture.firmware_symbols   the firmware archives reference no heap, clock, thread, I/O,
#                                   OS randomness or libm (nm -u; check_symbols.cmake)
#   architecture.hal_sim_includes   hal/sim and its headers reach (transitively) no firmware module
#                                   above core and no hal/linux header
#   architecture.hal_sim_links      ff_hal_sim links (transitively) no firmware module above core
#                                   and not ff_hal_linux
#   architecture.*_selftest         each check fails on planted violations (fixtures/)
add_executable(ff_include_check include_check.cpp)
target_link_libraries(ff_include_check PRIVATE footfollow::flags)

set(root ${PROJECT_SOURCE_DIR})
set(fixtures ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)

# <atomic> too: firmware objects belong to one thread at a time (each header names it); sharing
# between threads is the platform's queues' job, and std::atomic of a wide type may take a lock
# in libatomic. <random>: std::random_device is the OS, the distributions differ between
# standard libraries (firmware has footfollow/core/rng.hpp).
set(ff_fw_forbid
  --forbid "OS header=^[<\"](unistd\\.h|fcntl\\.h|pthread\\.h|sys/.*|linux/.*|asm/.*|termios\\.h|poll\\.h|sched\\.h|signal\\.h|csignal|dlfcn\\.h|syslog\\.h)[>\"]$"
  --forbid "clock=^[<\"](time\\.h|ctime|chrono)[>\"]$"
  --forbid "threads=^[<\"](thread|mutex|shared_mutex|condition_variable|future|semaphore|latch|barrier|stop_token|atomic|stdatomic\\.h|threads\\.h)[>\"]$"
  --forbid "I/O=^[<\"](iostream|fstream|sstream|istream|ostream|syncstream|spanstream|print|cstdio|stdio\\.h|filesystem)[>\"]$"
  --forbid "OS randomness=^[<\"]random[>\"]$"
  --forbid "OpenCV=^[<\"]opencv2?/")
add_test(NAME architecture.firmware_includes
         COMMAND ff_include_check --root ${root} --scan firmware ${ff_fw_forbid})
add_test(NAME architecture.firmware_includes_selftest
         COMMAND ff_include_check --root ${fixtures} --scan firmware ${ff_fw_forbid} --expect 3)

set(ff_sim_forbid
  --forbid "firmware module above core=^\"footfollow/(colour|camera|track|control|follow)/"
  --forbid "hal/linux=^\"footfollow/hal/linux/")
set(ff_sim_scan --scan hal/sim hal/include/footfollow/hal/sim --include-root hal/include firmware/include --transitive)
add_test(NAME architecture.hal_sim_includes
         COMMAND ff_include_check --root ${root} ${ff_sim_scan} ${ff_sim_forbid})
add_test(NAME architecture.hal_sim_includes_selftest
         COMMAND ff_include_check --root ${fixtures} ${ff_sim_scan} ${ff_sim_forbid} --expect 2)

# Symbols: every firmware module's archive, with the named exceptions of check_symbols.cmake.
get_target_property(ff_fw_libs ff_firmware INTERFACE_LINK_LIBRARIES)
set(ff_fw_archives)
foreach(t ${ff_fw_libs})
  list(APPEND ff_fw_archives $<TARGET_FILE:${t}>)
endforeach()
list(JOIN ff_fw_archives "|" ff_fw_archives)
add_test(NAME architecture.firmware_symbols
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DLIBS=${ff_fw_archives}" -DLIBM_OBJECTS=hprime_reference.cpp.o
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
add_library(ff_arch_fixture_impure STATIC ${fixtures}/firmware/src/m/impure.cpp)
target_compile_definitions(ff_arch_fixture_impure PRIVATE FF_FIXTURE_COMPILED)
add_test(NAME architecture.firmware_symbols_selftest
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBS=$<TARGET_FILE:ff_arch_fixture_impure> -DEXPECT=4
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)

# Links: walk ff_hal_sim's link graph now (configure time) and let the test report it.
set(ff_sim_forbidden_targets ff_fw_colour ff_fw_camera ff_fw_track ff_fw_control ff_fw_follow ff_firmware ff_hal_linux)
# Appends "<chain> -> <target>" to out_var for every forbidden target reachable from t.
function(ff_arch_walk_links t chain forbidden out_var)
  set(found ${${out_var}})
  foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(deps ${t} ${prop})
    foreach(d ${deps})
      if(d MATCHES "^\\$<(BUILD_INTERFACE|LINK_ONLY):(.+)>$")
        set(d ${CMAKE_MATCH_2})
      endif()
      if(d MATCHES "^::@" OR NOT TARGET ${d})
        continue()
      endif()
      get_target_property(real ${d} ALIASED_TARGET)
      if(real)
        set(d ${real})
      endif()
      get_property(seen GLOBAL PROPERTY ff_arch_seen)
      if(d IN_LIST seen)
        continue()
      endif()
      set_property(GLOBAL APPEND PROPERTY ff_arch_seen ${d})
      if(d IN_LIST forbidden)
        list(APPEND found "${chain} -> ${d}")  # the first forbidden step is the finding
      else()
        ff_arch_walk_links(${d} "${chain} -> ${d}" "${forbidden}" found)
      endif()
    endforeach()
  endforeach()
  set(${out_var} ${found} PARENT_SCOPE)
endfunction()
# Writes one "VIOLATION: links <chain>" line per forbidden target root reaches.
function(ff_arch_link_report root file)
  set_property(GLOBAL PROPERTY ff_arch_seen "")
  set(edges)
  if(TARGET ${root})
    ff_arch_walk_links(${root} ${root} "${ff_sim_forbidden_targets}" edges)
  endif()
  set(report "")
  foreach(e ${edges})
    string(APPEND report "VIOLATION: links ${e}\n")
  endforeach()
  file(WRITE ${file} "${report}")
endfunction()
ff_arch_link_report(ff_hal_sim ${CMAKE_CURRENT_BINARY_DIR}/hal_sim_links.txt)
add_test(NAME architecture.hal_sim_links
         COMMAND ${CMAKE_COMMAND} -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/hal_sim_links.txt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report.cmake)
# Self-test: a planted chain fixture_sim -> fixture_mid -> ff_fw_track (through an alias and a
# generator expression) next to an allowed ff_fw_core.
add_library(ff_arch_fixture_mid INTERFACE)
target_link_libraries(ff_arch_fixture_mid INTERFACE footfollow::fw_track)
add_library(ff_arch_fixture_sim INTERFACE)
target_link_libraries(ff_arch_fixture_sim INTERFACE $<BUILD_INTERFACE:ff_arch_fixture_mid> footfollow::fw_core)
ff_arch_link_report(ff_arch_fixture_sim ${CMAKE_CURRENT_BINARY_DIR}/fixture_links.txt)
add_test(NAME architecture.hal_sim_links_selftest
         COMMAND ${CMAKE_COMMAND} -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/fixture_links.txt -DEXPECT=1
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report.cmake)
set_tests_properties(architecture.firmware_includes architecture.firmware_includes_selftest
                     architecture.hal_sim_includes architecture.hal_sim_includes_selftest
                     architecture.firmware_symbols architecture.firmware_symbols_selftest
                     architecture.hal_sim_links architecture.hal_sim_links_selftest PROPERTIES LABELS "architecture" TIMEOUT 120)
