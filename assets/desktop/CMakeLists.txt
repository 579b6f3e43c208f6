# Desktop integration (freedesktop conventions) of an installed Tangible, its man page, and the Debian
# package (CPack). Application id: org.tangible.Tangible (the desktop entry, the icon and the metainfo).
#   share/applications/org.tangible.Tangible.desktop      menu entry, "Open with Tangible" for its MIME types
#   share/icons/hicolor/{scalable,256x256}/apps/           the icon (make_icon.py: drawn by this project)
#   share/mime/packages/org.tangible.Tangible.xml          .vrm and .tangible.json (glTF types are standard)
#   share/metainfo/org.tangible.Tangible.metainfo.xml      AppStream (software centres)
#   share/man/man1/tangible.1.gz                           from tangible --help (help_to_man.py)
include(GNUInstallDirs)
set(TANGIBLE_APP_ID org.tangible.Tangible)

# Where the project is published: the metainfo's homepage, and its screenshot (docs/images) under it. The
# default is a placeholder; a release sets the real one (-DTANGIBLE_PROJECT_URL=https://...).
set(TANGIBLE_PROJECT_URL "https://tangible.example.org" CACHE STRING "Project homepage (AppStream metainfo)")
set(TANGIBLE_MAINTAINER "Tangible developers <tangible@example.org>" CACHE STRING "Debian package maintainer")
string(TIMESTAMP TANGIBLE_RELEASE_DATE "%Y-%m-%d" UTC)  # honours SOURCE_DATE_EPOCH
configure_file(${TANGIBLE_APP_ID}.metainfo.xml.in ${CMAKE_CURRENT_BINARY_DIR}/${TANGIBLE_APP_ID}.metainfo.xml @ONLY)

install(FILES ${TANGIBLE_APP_ID}.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES tangible.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps
        RENAME ${TANGIBLE_APP_ID}.svg)
install(FILES tangible-256.png DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/256x256/apps
        RENAME ${TANGIBLE_APP_ID}.png)
install(FILES ${TANGIBLE_APP_ID}.mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages
        RENAME ${TANGIBLE_APP_ID}.xml)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${TANGIBLE_APP_ID}.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)

if(TARGET tangible)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(man_page ${CMAKE_CURRENT_BINARY_DIR}/tangible.1.gz)
  add_custom_command(OUTPUT ${man_page}
    COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/help_to_man.py $<TARGET_FILE:tangible> ${PROJECT_VERSION} ${man_page}
    DEPENDS tangible ${CMAKE_CURRENT_SOURCE_DIR}/help_to_man.py
    COMMENT "Writing tangible.1 from tangible --help"
    VERBATIM)
  add_custom_target(tangible_man ALL DEPENDS ${man_page})
  install(FILES ${man_page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

# The Debian package: cpack -G DEB in the build folder. Depends on shared libraries is computed by
# dpkg-shlibdeps; the rest are what the binary loads or reads at run time without linking it: the UI font
# (app/ui_font_file.cpp) and Mesa's EGL/GL drivers (offscreen rendering, loaded by libglvnd).
set(CPACK_PACKAGE_NAME tangible)
set(CPACK_PACKAGE_VENDOR "Tangible")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "animate a rigged 3D character with a small modular controller")
set(CPACK_PACKAGE_DESCRIPTION
    "Tangible opens a rigged glTF or VRM character, designs the small physical device of joints and splitters that best spans its poses, shows assembly instructions, and records what the device plays as glTF animation. A device simulator is included.")
set(CPACK_PACKAGE_CONTACT "${TANGIBLE_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core, libegl-mesa0, libgl1-mesa-dri")
set(CPACK_GENERATOR DEB)
include(CPack)
