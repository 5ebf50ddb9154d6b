# The Debian package: cpack -G DEB into a scratch folder, dpkg-deb -x into a scratch root (never
# installed), the command run from there, and a find_package consumer built against it
# (consumer/: one header; install_consumer compiles every header, test/install/).
if(JAIA_AIE_SANITIZE)
  return() # the package is made from the optimised build, never from the sanitizers' one
endif()
find_program(JAIA_AIE_DPKG_DEB dpkg-deb)
if(NOT JAIA_AIE_DPKG_DEB)
  message(STATUS "dpkg-deb not found (not a Debian system): no package_deb test")
  return()
endif()
add_test(NAME package_deb
  COMMAND ${CMAKE_COMMAND}
    -DCPACK=${CMAKE_CPACK_COMMAND}
    -DCPACK_CONFIG=${CMAKE_BINARY_DIR}/CPackConfig.cmake
    -DBUILD_CONFIG=$<CONFIG>
    -DBUILT_CLI=$<TARGET_FILE:jaia-aie>
    -DVERSION=${PROJECT_VERSION}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_deb
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_package_test.cmake)
set_tests_properties(package_deb PROPERTIES LABELS package TIMEOUT 300 COST 100) # long: first
