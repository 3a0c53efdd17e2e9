"""The operators: lip-sync the active mesh from the panel's line, and fill in its mouth shapes.

Pressed in the interface, the lip-sync runs vocalip in the background and shows its progress in the status bar
(Esc cancels); run from a script (bpy.ops.vocalip.lip_sync()), it waits. Either way every failure is one line
in the panel and in Blender's report, never a traceback.
"""

import traceback

import bpy

from . import cli, keying, line, morphs, properties


def set_message(settings, text, is_error):
    settings.message = text
    settings.message_is_error = is_error


def fail(operator, context, message):
    set_message(context.scene.vocalip, message, True)
    operator.report({"ERROR"}, message)
    return {"CANCELLED"}


class VOCALIP_OT_lip_sync(bpy.types.Operator):
    bl_idname = "vocalip.lip_sync"
    bl_label = "Lip-sync"
    bl_description = "Key the active mesh's mouth shapes from the line's sound and text with vocalip"
    bl_options = {"REGISTER", "UNDO"}

    _run = None
    _job = None
    _timer = None

    @classmethod
    def poll(cls, context):
        return context.scene is not None

    def start(self, context):
        settings = context.scene.vocalip
        self._job = line.line_job(context)
        prefs = properties.preferences(context)
        program = cli.find_cli(prefs.cli_path if prefs else "")
        model = bpy.path.abspath(settings.model) if settings.model else None
        self._run = cli.Run(program, self._job.audio, line.scene_fps(context.scene), settings.language,
                            text=self._job.text, text_file=self._job.text_file, model=model)

    def finish(self, context):
        settings = context.scene.vocalip
        job = self._job
        weights = self._run.result()
        notes = list(self._run.warnings)
        self._run = None
        if sorted(weights.get("targets", [])) != sorted(morphs.TARGETS):
            raise cli.VocalipError("vocalip's output has other targets than a i u e o; update vocalip")
        action = keying.key_line(job.obj, job.line, weights, job.shape_keys, job.start_frame, settings.tolerance,
                                 settings.interpolation)
        for target, shape_key in job.shape_keys.items():  # shown in the panel: what was keyed, to change by hand
            setattr(job.obj.vocalip_mouth, target, shape_key)
        frames = max(len(v) for v in weights["weights"].values())
        if job.sound_from_file:
            line.ensure_sound_strip(context.scene, job, frames)
        keys = sum(len(curve.keyframe_points) for curve in action.fcurves)
        if job.missing_targets:
            notes.append(f"no shape key for {' '.join(job.missing_targets)}: not keyed")
        summary = (f"keyed '{job.line}' on {job.obj.name}: {len(job.shape_keys)} shape keys, {keys} keys, "
                   f"frames {job.start_frame}-{job.start_frame + frames - 1}")
        set_message(settings, "; ".join([summary] + notes), False)
        self.report({"WARNING"} if notes else {"INFO"}, settings.message)
        return {"FINISHED"}

    def guarded(self, context, step):
        try:
            return step(context)
        except cli.VocalipError as error:
            self.stop(context)
            return fail(self, context, str(error))
        except Exception as error:  # a bug of the add-on: still one line for the user, the details in the console
            traceback.print_exc()
            self.stop(context)
            return fail(self, context, f"vocalip add-on failed unexpectedly ({type(error).__name__}: {error}); "
                                      "please report it with the console's output")

    def execute(self, context):
        def run(context):
            self.start(context)
            return self.finish(context)
        return self.guarded(context, run)

    def invoke(self, context, event):
        def begin(context):
            self.start(context)
            self._timer = context.window_manager.event_timer_add(0.1, window=context.window)
            context.window_manager.modal_handler_add(self)
            self.show_progress(context)
            return {"RUNNING_MODAL"}
        return self.guarded(context, begin)

    def modal(self, context, event):
        if event.type == "ESC":
            self.stop(context)
            set_message(context.scene.vocalip, "lip-sync cancelled", False)
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        if not self._run.poll():
            self.show_progress(context)
            return {"RUNNING_MODAL"}

        def end(context):
            self.clear_progress(context)
            return self.finish(context)
        return self.guarded(context, end)

    def show_progress(self, context):
        if context.workspace is not None:
            context.workspace.status_text_set(f"vocalip: {self._run.stage} {int(self._run.progress * 100)}%  (Esc cancels)")

    def clear_progress(self, context):
        if self._timer is not None:
            context.window_manager.event_timer_remove(self._timer)
            self._timer = None
        if context.workspace is not None:
            context.workspace.status_text_set(None)

    def stop(self, context):
        self.clear_progress(context)
        if self._run is not None:
            self._run.cancel()
            self._run = None


class VOCALIP_OT_find_mouth_shapes(bpy.types.Operator):
    bl_idname = "vocalip.find_mouth_shapes"
    bl_label = "Find mouth shapes"
    bl_description = "Set each vowel's shape key from the names vocalip knows (VRM, VRoid, MMD, visemes, ...)"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return context.object is not None and context.object.type == "MESH"

    def execute(self, context):
        obj = context.object
        key = obj.data.shape_keys
        found = morphs.find_vowel_keys([b.name for b in key.key_blocks] if key else [])
        for target in morphs.TARGETS:
            setattr(obj.vocalip_mouth, target, found.get(target, ""))
        if not found:
            try:
                line.mouth_shapes(obj)  # for its message
            except cli.VocalipError as error:
                return fail(self, context, str(error))
        set_message(context.scene.vocalip, f"found {len(found)} of 5 mouth shapes on {obj.name}", False)
        return {"FINISHED"}


CLASSES = (VOCALIP_OT_lip_sync, VOCALIP_OT_find_mouth_shapes)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
