# Proves the firmware core installs with a package config: install this build into a temporary
# prefix, then configure and build a small consumer that does find_package(footfollow).
add_test(NAME install_package_config
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check
    -DSANITIZE=${FF_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install_package_config PROPERTIES LABELS "install" TIMEOUT 600)
