"""vocalip for Blender: lip-sync a character's mouth shape keys from a sound strip or file and its text.

The panel is in the 3D view's sidebar (N), tab "vocalip". It runs the vocalip command line tool (found on PATH,
or set in the add-on's preferences) at the scene's frame rate and keys the active mesh's vowel shape keys
(VRM, VRoid, MMD, A I U E O, visemes: found as vocalip finds morphs) on an action of the line's own, played by
an NLA strip at the line's start frame.
"""

bl_info = {
    "name": "vocalip lip sync",
    "author": "the vocalip developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D View > Sidebar > vocalip",
    "description": "Lip-sync animation of a i u e o mouth shapes from speech and its text",
    "category": "Animation",
}

from . import operators, panel, properties  # noqa: E402  (bl_info must come first for Blender's reader)

_modules = (properties, operators, panel)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
