# CPack settings of the Debian package (cpack -G DEB): everything `cmake --install` installs,
# under /usr, with the shared-library dependencies found by dpkg-shlibdeps and the figures'
# matplotlib as a dependency.
set(CPACK_PACKAGE_NAME apfc)
set(CPACK_PACKAGE_VENDOR "the apfc developers")
set(CPACK_PACKAGE_CONTACT "the apfc developers <apfc@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Adaptive position/force control of constrained robot arms without a force sensor")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3-matplotlib, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "libeigen3-dev, libboost-dev, libyaml-cpp-dev, nlohmann-json3-dev, liburdfdom-dev")
include(CPack)
