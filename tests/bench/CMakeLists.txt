# Benchmark programs (never tests): each prints its figure against a named peer from the same run.

# bench_jitter: control-tick wake-up latency vs cyclictest (rt-tests).
if(TARGET ff_platform AND TARGET ff_hal_linux)
  add_executable(bench_jitter bench_jitter.cpp)
  target_link_libraries(bench_jitter PRIVATE footfollow::platform ff_hal_linux footfollow::flags Threads::Threads)
endif()

# bench_hprime: H' map of a VGA frame (BGR24, YUYV) vs cv::cvtColor(COLOR_BGR2HSV_FULL) (issue 2, 8a).
if(FF_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  find_package(OpenCV 4 QUIET COMPONENTS core imgproc)
  if(benchmark_FOUND AND OpenCV_FOUND AND TARGET ff_fw_colour)
    add_executable(bench_hprime bench_hprime.cpp)
    target_link_libraries(bench_hprime PRIVATE ff_fw_colour benchmark::benchmark ${OpenCV_LIBS} footfollow::flags)
    target_include_directories(bench_hprime PRIVATE ${OpenCV_INCLUDE_DIRS})
  endif()
endif()

# bench_vision_step: one full vision step (YUYV VGA -> s, 2 x 1200 particles) vs OpenCV's CamShift
# pipeline (cvtColor + calcBackProject + CamShift) on the same frame (issue 2, 8b).
if(FF_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  find_package(OpenCV 4 QUIET COMPONENTS core imgproc video)
  if(benchmark_FOUND AND OpenCV_FOUND AND TARGET ff_fw_track)
    add_executable(bench_vision_step bench_vision_step.cpp)
    target_link_libraries(bench_vision_step PRIVATE ff_fw_track benchmark::benchmark ${OpenCV_LIBS} footfollow::flags)
    target_include_directories(bench_vision_step PRIVATE ${OpenCV_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests)
  endif()
endif()

# bench_world_render: simulated camera frame (hal/sim/world) vs OpenCV sensor+ISP only (issue 5, items 3 and 7).
if(FF_BUILD_BENCHMARKS AND TARGET ff_hal_sim)
  find_package(OpenCV 4 QUIET COMPONENTS core imgproc)
  if(OpenCV_FOUND)
    add_executable(bench_world_render bench_world_render.cpp)
    target_link_libraries(bench_world_render PRIVATE footfollow::hal_sim ${OpenCV_LIBS} footfollow::flags)
    target_include_directories(bench_world_render PRIVATE ${OpenCV_INCLUDE_DIRS})
  endif()
endif()

# bench_sim_speed: the simulated run of the robot's program, simulated s per wall s and per CPU s.
if(TARGET ff_platform_sim)
  add_executable(bench_sim_speed bench_sim_speed.cpp)
  target_link_libraries(bench_sim_speed PRIVATE footfollow::platform_sim footfollow::flags)
endif()
