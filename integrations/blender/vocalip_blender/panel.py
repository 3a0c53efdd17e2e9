"""The sidebar panel of the 3D view (N panel, tab "vocalip") for the active mesh."""

import bpy

from . import morphs


class VOCALIP_PT_lip_sync(bpy.types.Panel):
    bl_label = "Lip sync"
    bl_idname = "VOCALIP_PT_lip_sync"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "vocalip"

    @classmethod
    def poll(cls, context):
        return context.object is not None and context.object.type == "MESH"

    def draw(self, context):
        layout = self.layout
        scene = context.scene
        settings = scene.vocalip
        obj = context.object

        column = layout.column(align=True)
        column.row(align=True).prop(settings, "sound_source", expand=True)
        if settings.sound_source == "STRIP":
            if scene.sequence_editor:
                column.prop_search(settings, "sound_strip", scene.sequence_editor, "sequences_all", text="")
            else:
                column.label(text="The sequencer has no strips", icon="INFO")
        else:
            column.prop(settings, "sound_file", text="")
            column.prop(settings, "start_frame")

        column = layout.column(align=True)
        column.row(align=True).prop(settings, "text_source", expand=True)
        field = {"FIELD": "text", "TEXT_BLOCK": "text_block", "FILE": "text_file"}.get(settings.text_source)
        if field:
            column.prop(settings, field, text="")
        else:
            column.label(text="Phones recognised from the voice", icon="INFO")
        row = layout.row()
        row.label(text="Language")
        row.prop(settings, "language", text="")

        box = layout.box()
        row = box.row()
        row.label(text="Mouth shapes")
        row.operator("vocalip.find_mouth_shapes", text="", icon="VIEWZOOM")
        key = obj.data.shape_keys
        for target in morphs.TARGETS:
            if key:
                box.prop_search(obj.vocalip_mouth, target, key, "key_blocks")
            else:
                box.prop(obj.vocalip_mouth, target)

        row = layout.row(align=True)
        row.prop(settings, "interpolation", text="")
        row.prop(settings, "tolerance")
        layout.prop(settings, "model")
        layout.operator("vocalip.lip_sync", icon="SPEAKER")
        if settings.message:
            box = layout.box()
            icon = "ERROR" if settings.message_is_error else "INFO"
            # Long messages wrap over lines of about the panel's width.
            words, lines = settings.message.split(), [""]
            for word in words:
                if len(lines[-1]) + len(word) > 42 and lines[-1]:
                    lines.append("")
                lines[-1] += (" " if lines[-1] else "") + word
            for number, text in enumerate(lines):
                box.label(text=text, icon=icon if number == 0 else "BLANK1")


def register():
    bpy.utils.register_class(VOCALIP_PT_lip_sync)


def unregister():
    bpy.utils.unregister_class(VOCALIP_PT_lip_sync)
