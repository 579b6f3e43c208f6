<?xml version="1.0" encoding="UTF-8"?>
<!-- Shared MIME info for the types Tangible opens that the freedesktop database does not define (it has
     model/gltf-binary and model/gltf+json): VRM avatars (binary glTF with the VRM extension, named .vrm)
     and Tangible's project file (JSON next to the character, "Dragon.tangible.json"). -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="model/x-vrm">
    <comment>VRM avatar</comment>
    <acronym>VRM</acronym>
    <sub-class-of type="model/gltf-binary"/>
    <glob pattern="*.vrm"/>
  </mime-type>
  <mime-type type="application/x-tangible-project">
    <comment>Tangible project</comment>
    <sub-class-of type="application/json"/>
    <glob pattern="*.tangible.json" weight="60"/>
  </mime-type>
</mime-info>
