# `cpack -G DEB` (run in the build directory): one Debian package with the command, the
# static library, its headers, CMake package and pkg-config file, and the Python module.
# The runtime dependencies are Debian 12's packages of what the binaries link.
set(CPACK_PACKAGE_NAME mrfmesh)
set(CPACK_PACKAGE_VENDOR "mrfmesh")
set(CPACK_PACKAGE_CONTACT "mrfmesh developers <mrfmesh@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "feature-preserving mesh denoising and ridge detection (Markov Random Fields)")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6, libstdc++6, libgcc-s1, libgomp1, libfmt9, libgmp10, libmpfr6, python3, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, libfmt-dev, libgmp-dev, libmpfr-dev, python3-matplotlib")
include(CPack)
