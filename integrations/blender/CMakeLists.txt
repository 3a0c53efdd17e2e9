# The Blender add-on, zipped for Blender's "Install from disk": the Python package and vocalip's own table of
# morph names (data/export/gltf_morphs.tsv, the one the CLI embeds), so both find the same shape keys.
file(GLOB VOCALIP_BLENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vocalip_blender/*.py)
set(VOCALIP_BLENDER_STAGE ${CMAKE_BINARY_DIR}/integrations/stage)
set(zip ${CMAKE_BINARY_DIR}/integrations/vocalip_blender.zip)
add_custom_command(OUTPUT ${zip}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${VOCALIP_BLENDER_STAGE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${VOCALIP_BLENDER_STAGE}/vocalip_blender
  COMMAND ${CMAKE_COMMAND} -E copy ${VOCALIP_BLENDER_SOURCES} ${CMAKE_SOURCE_DIR}/data/export/gltf_morphs.tsv
          ${VOCALIP_BLENDER_STAGE}/vocalip_blender/
  COMMAND ${CMAKE_COMMAND} -E chdir ${VOCALIP_BLENDER_STAGE} ${CMAKE_COMMAND} -E tar cf ${zip} --format=zip vocalip_blender
  DEPENDS ${VOCALIP_BLENDER_SOURCES} ${CMAKE_SOURCE_DIR}/data/export/gltf_morphs.tsv
  COMMENT "Zipping the Blender add-on")
add_custom_target(blender_addon ALL DEPENDS ${zip})
install(FILES ${zip} DESTINATION share/vocalip)
