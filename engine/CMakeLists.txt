include(GNUInstallDirs)
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(learning)
add_subdirectory(scenarios)
add_subdirectory(robot)
add_subdirectory(sim)
add_subdirectory(control)
add_subdirectory(game)
add_subdirectory(scene)

# The installed engine: each module a component of the StickyHands package, its library as
# StickyHands::<module>, its headers under include/sticky/<module>; a consumer asking for one
# component gets the components it needs and finds only their dependencies
# (examples/learner, built against the installed package in .ci/run).
include(CMakePackageConfigHelpers)
set(STICKY_CONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/StickyHands)
foreach(module core io learning scenarios robot sim control game scene)
  set_target_properties(sticky_${module} PROPERTIES EXPORT_NAME ${module})
  install(TARGETS sticky_${module} EXPORT StickyHands_${module}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${module}/include/sticky DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT StickyHands_${module} NAMESPACE StickyHands::
    FILE StickyHands_${module}.cmake DESTINATION ${STICKY_CONFIG_DIR})
endforeach()
configure_package_config_file(StickyHandsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/StickyHandsConfig.cmake INSTALL_DESTINATION ${STICKY_CONFIG_DIR})
# 0.x: a minor version may change the interface
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/StickyHandsConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/StickyHandsConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/StickyHandsConfigVersion.cmake DESTINATION ${STICKY_CONFIG_DIR})
