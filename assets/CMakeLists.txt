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
