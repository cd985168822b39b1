# The Debian package: `cpack -G DEB` in the build folder makes pccbf_<version>_amd64.deb.
# dpkg-shlibdeps derives Depends from the libraries the binary links. What is found at run
# time is named here: the Mesa EGL driver and llvmpipe (loaded through libglvnd), the ffmpeg
# program that encodes video.mp4, and the panel's font (render.font_path).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pccbf)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "pccbf maintainers <maintainers@users.noreply.pccbf.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Offline replay of the PCCBF-MPC navigation pipeline on ROS 1 bags")
set(CPACK_PACKAGE_DESCRIPTION
  "pccbf re-runs dynamic obstacle detection, the forward-time-domain map, risk points and the\n\
CBF-NMPC of Liang, Yang and Dai (IROS 2025) on ZED2i ROS 1 bags, frame by frame in bag time.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libegl-mesa0, libgl1-mesa-dri, ffmpeg, fonts-dejavu-core")
set(CPACK_STRIP_FILES ON)
include(CPack)
