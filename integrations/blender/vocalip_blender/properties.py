"""What the panel edits: the line (on the scene), the mouth shapes (on each object), the CLI's path (preferences)."""

import bpy

ADDON = __package__


class VocalipPreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON

    cli_path: bpy.props.StringProperty(
        name="vocalip program", subtype="FILE_PATH",
        description="The vocalip executable; empty: vocalip on PATH")

    def draw(self, context):
        self.layout.prop(self, "cli_path")


class VocalipLine(bpy.types.PropertyGroup):
    """The line to lip-sync: its sound, its text, its language, where it starts, how it is keyed."""
    sound_source: bpy.props.EnumProperty(
        name="Sound", items=[("STRIP", "Sound strip", "A sound strip of the scene's sequencer"),
                             ("FILE", "File", "An audio file; it is added to the sequencer as a sound strip")])
    sound_strip: bpy.props.StringProperty(name="Strip", description="The sequencer's sound strip to lip-sync")
    sound_file: bpy.props.StringProperty(name="File", subtype="FILE_PATH", description="WAV, FLAC or OGG")
    text_source: bpy.props.EnumProperty(
        name="Text", items=[("FIELD", "Typed", "The text typed here"),
                            ("TEXT_BLOCK", "Text block", "A text block of this .blend"),
                            ("FILE", "File", "A UTF-8 text file"),
                            ("NONE", "None", "No text: the phones are recognised from the voice alone (less accurate)")])
    text: bpy.props.StringProperty(name="Text", description="What is said in the sound")
    text_block: bpy.props.PointerProperty(name="Text block", type=bpy.types.Text)
    text_file: bpy.props.StringProperty(name="Text file", subtype="FILE_PATH")
    language: bpy.props.EnumProperty(
        name="Language", items=[("auto", "By script", "Japanese if the text is written in Japanese, else English"),
                                ("en", "English", ""), ("ja", "Japanese", "")])
    start_frame: bpy.props.IntProperty(name="Start frame", default=1,
                                       description="Where the sound file starts (a strip starts where it is)")
    interpolation: bpy.props.EnumProperty(
        name="Keys", items=[("LINEAR", "Linear", "Fewest keys, exactly within the tolerance"),
                            ("BEZIER", "Bezier", "Smooth curves, keys added until within the tolerance")])
    tolerance: bpy.props.FloatProperty(name="Tolerance", default=0.01, min=0.0, max=0.2, precision=3,
                                       description="How far the keyed curves may stray from vocalip's weights")
    model: bpy.props.StringProperty(name="Model", subtype="FILE_PATH",
                                    description="A vocalip model (from vocalip train --adapt); empty: the built-in one")
    # What the last run said, shown in the panel: errors and warnings, never a traceback.
    message: bpy.props.StringProperty(name="Message")
    message_is_error: bpy.props.BoolProperty()


def _mouth_shape(target):
    return bpy.props.StringProperty(name=target, description=f"The shape key of the mouth shape '{target}'")


class VocalipMouthShapes(bpy.types.PropertyGroup):
    """Per object: the shape key of each vowel; empty ones are found from vocalip's table when keying."""
    a: _mouth_shape("a")
    i: _mouth_shape("i")
    u: _mouth_shape("u")
    e: _mouth_shape("e")
    o: _mouth_shape("o")


CLASSES = (VocalipPreferences, VocalipLine, VocalipMouthShapes)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.vocalip = bpy.props.PointerProperty(type=VocalipLine)
    bpy.types.Object.vocalip_mouth = bpy.props.PointerProperty(type=VocalipMouthShapes)


def unregister():
    del bpy.types.Object.vocalip_mouth
    del bpy.types.Scene.vocalip
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)


def preferences(context):
    addon = context.preferences.addons.get(ADDON)
    return addon.preferences if addon else None

