"""The add-on in Blender's real interface (a window on a virtual X display): the panel draws, and pressing
Lip-sync runs vocalip in the background (the modal operator, polled from a timer) and keys the mesh.

  xvfb-run blender --factory-startup --python ui_test.py -- ZIP VOCALIP WAV TXT

Exits 0 when every check passed, 1 otherwise (printing which).
"""

import os
import sys
import traceback

import bpy

ZIP, VOCALIP, WAV, TXT = sys.argv[sys.argv.index("--") + 1:][:4]
state = {"step": 0, "drawn": 0, "draw_errors": [], "failures": []}


def check(condition, what):
    print(("ok: " if condition else "FAILED: ") + what)
    if not condition:
        state["failures"].append(what)


def install():
    bpy.ops.preferences.addon_install(filepath=ZIP)
    bpy.ops.preferences.addon_enable(module="vocalip_blender")
    bpy.context.preferences.addons["vocalip_blender"].preferences.cli_path = VOCALIP
    # The panel draws only while its sidebar tab is the active one, and Blender 3.4 cannot switch tabs from
    # Python: it is moved into the tab a new window shows (Item), and its draw is counted.
    from vocalip_blender import panel
    bpy.utils.unregister_class(panel.VOCALIP_PT_lip_sync)
    draw = panel.VOCALIP_PT_lip_sync.draw

    def counted_draw(self, context):
        try:
            draw(self, context)
            state["drawn"] += 1
        except Exception:
            state["draw_errors"].append(traceback.format_exc())
            raise

    panel.VOCALIP_PT_lip_sync.draw = counted_draw
    panel.VOCALIP_PT_lip_sync.bl_category = "Item"
    bpy.utils.register_class(panel.VOCALIP_PT_lip_sync)


def view3d():
    for window in bpy.context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                return window, area
    raise RuntimeError("no 3D view in the window")


def finish(code):
    sys.stdout.flush()
    os._exit(code)


def tick():
    try:
        return step()
    except Exception:
        traceback.print_exc()
        finish(1)


def step():
    window, area = view3d()
    state["step"] += 1
    scene = bpy.context.scene
    if state["step"] == 1:
        obj = scene.objects["Cube"]
        obj.shape_key_add(name="Basis")
        for name in ("Fcl_MTH_A", "Fcl_MTH_I", "Fcl_MTH_U", "Fcl_MTH_E", "Fcl_MTH_O"):
            obj.shape_key_add(name=name)
        bpy.context.view_layer.objects.active = obj
        settings = scene.vocalip
        settings.sound_source, settings.sound_file, settings.text_source, settings.text_file = "FILE", WAV, "FILE", TXT
        area.spaces[0].show_region_ui = True
        area.tag_redraw()
        return 1.0
    if state["step"] == 2:
        check(state["drawn"] > 0, "the panel draws in the 3D view's sidebar")
        region = next(r for r in area.regions if r.type == "WINDOW")
        with bpy.context.temp_override(window=window, area=area, region=region):
            result = bpy.ops.vocalip.lip_sync("INVOKE_DEFAULT")
        check(result == {"RUNNING_MODAL"}, f"pressing Lip-sync runs vocalip in the background ({result})")
        state["drawn_before"] = state["drawn"]
        return 0.2
    if not scene.vocalip.message and state["step"] < 300:
        return 0.2  # still running: the interface keeps drawing meanwhile
    obj = scene.objects["Cube"]
    message = scene.vocalip.message
    check(not scene.vocalip.message_is_error and message.startswith("keyed 'hello' on Cube"), f"the run keyed: {message}")
    check(obj.vocalip_mouth.a == "Fcl_MTH_A", "the panel shows the shape keys it keyed")
    check(obj.data.shape_keys.animation_data and len(obj.data.shape_keys.animation_data.nla_tracks) == 1,
          "one NLA track")
    check(scene.sequence_editor is not None and len(scene.sequence_editor.sequences_all) == 1, "one sound strip")
    check(not state["draw_errors"], "the panel drew without an error " + "".join(state["draw_errors"]))
    finish(1 if state["failures"] else 0)


install()
bpy.app.timers.register(tick, first_interval=2.0)
