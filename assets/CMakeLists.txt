# assets: the bundled demo characters (four creatures, and a creature head with expression blend shapes,
# face.glb) and the kits; the generator that makes the characters.
add_subdirectory(generator)

# `generate_assets` rewrites the committed creatures in the source tree (run it after changing the generator;
# tests check that the committed files match a fresh run byte for byte).
add_custom_target(generate_assets
  COMMAND tangible_generate ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS tangible_generate
  COMMENT "Writing assets/{dragon,scorpion,horse,dancer,face}.glb and assets/dancer_vrm{1,0}.vrm"
  VERBATIM)

# cmake --install: the demo characters, kits and plans in PREFIX/share/tangible (app/assets_dir.cpp finds
# them from PREFIX/bin/tangible); the desktop integration and the package in desktop/.
include(GNUInstallDirs)
install(FILES dragon.glb scorpion.glb horse.glb dancer.glb face.glb DESTINATION ${CMAKE_INSTALL_DATADIR}/tangible)
install(DIRECTORY kits plans DESTINATION ${CMAKE_INSTALL_DATADIR}/tangible)
add_subdirectory(desktop)
