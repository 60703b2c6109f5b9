# Test helpers. Each folder under tests/ that mirrors a source folder becomes one gtest
# executable built from its *_test.cpp files, registered with CTest.
#
#   ff_add_test_dir(NAME <exe> DIR <folder> LIBS <libs...> [LABELS <labels...>])
find_package(Threads REQUIRED)
if(CMAKE_CROSSCOMPILING)
  # Debian's googletest package ships the sources: build them with the cross compiler.
  if(NOT TARGET GTest::gtest_main)
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
    add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
    # googletest's own CMake defines the GTest:: aliases.
  endif()
else()
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

function(ff_add_test_dir)
  cmake_parse_arguments(T "" "NAME;DIR" "LIBS;LABELS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${T_DIR}/*_test.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${T_NAME} ${srcs})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock footfollow::flags Threads::Threads)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # The repository root, for tests that read the project's own files (configs, docs).
  target_compile_definitions(${T_NAME} PRIVATE FF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Test discovery runs the binary, which needs the emulator when cross-compiling; list at test time.
  gtest_discover_tests(${T_NAME} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS "${T_LABELS}" TIMEOUT 900)
endfunction()
