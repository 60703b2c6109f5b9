# Device interfaces (include/footfollow/hal/*.hpp), pure wire codecs (arcos/, cia402/),
# Linux backends (linux/) and fakes plus the simulated world (sim/).
#
#   footfollow::hal        interfaces + codecs: pure, no OS; builds everywhere (also for aarch64 tests)
#   footfollow::hal_linux  V4L2, ARCOS serial/TCP, SocketCAN + CiA 402, IIO backends
#   footfollow::hal_sim    simulated devices: fakes, fake Pioneer, the world, its camera and light sensor
file(GLOB ff_hal_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/arcos/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cia402/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(ff_hal STATIC ${ff_hal_srcs})
add_library(footfollow::hal ALIAS ff_hal)
set_target_properties(ff_hal PROPERTIES EXPORT_NAME hal LINKER_LANGUAGE CXX POSITION_INDEPENDENT_CODE ON)
target_include_directories(ff_hal PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ff_hal PUBLIC footfollow::fw_core PRIVATE $<BUILD_INTERFACE:footfollow::flags>)
install(TARGETS ff_hal EXPORT footfollowTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

find_package(Threads REQUIRED)
file(GLOB ff_hal_linux_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/linux/*.cpp)
if(ff_hal_linux_srcs)
  add_library(ff_hal_linux STATIC ${ff_hal_linux_srcs})
  add_library(footfollow::hal_linux ALIAS ff_hal_linux)
  target_link_libraries(ff_hal_linux PUBLIC footfollow::hal Threads::Threads PRIVATE footfollow::flags)
endif()

file(GLOB_RECURSE ff_hal_sim_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
if(ff_hal_sim_srcs)
  add_library(ff_hal_sim STATIC ${ff_hal_sim_srcs})
  add_library(footfollow::hal_sim ALIAS ff_hal_sim)
  # Simulated devices only: the device interfaces and firmware/core's plain types, never the
  # firmware modules above core nor the Linux backends (tests/architecture checks it).
  target_link_libraries(ff_hal_sim PUBLIC footfollow::hal Threads::Threads PRIVATE footfollow::flags)
endif()
