# The pure core, one static library per module (footfollow::fw_<module>), gathered by the
# interface target footfollow::firmware. Rules (see docs/architecture.md):
#  - no OS headers, clocks, I/O, threads or OpenCV; time arrives as an input;
#  - allocation only at init; bit-identical outputs on every architecture for the same inputs+seed.
#
# Module dependencies (a module may use only those to its right):
#   follow -> control -> camera -> core
#   follow -> track -> colour -> core
add_library(ff_firmware INTERFACE)
add_library(footfollow::firmware ALIAS ff_firmware)
set_target_properties(ff_firmware PROPERTIES EXPORT_NAME firmware)

# In dependency order (cmake/FootfollowFirmware.cmake). Highway is the colour module's own
# business (its headers do not use it); Eigen is in the camera model's and the controllers' headers.
ff_add_firmware_module(core)
ff_add_firmware_module(colour DEPS core PRIVATE_LIBS hwy::hwy)
ff_add_firmware_module(camera DEPS core EIGEN)
ff_add_firmware_module(track DEPS colour core)
ff_add_firmware_module(control DEPS camera core EIGEN)
ff_add_firmware_module(follow DEPS control track camera colour core)
install(TARGETS ff_firmware EXPORT footfollowTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
