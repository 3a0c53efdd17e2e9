"""The Blender add-on in real Blender, headless: installed from the build's zip, run on the bundled example.

  blender -b --factory-startup --python-exit-code 1 --python addon_test.py -- ZIP VOCALIP WAV TXT [TEST ...]

Each test starts from an empty scene at 24 fps (not vocalip's default 30, so the scene's rate must reach the CLI),
builds a mesh with mouth shape keys, runs the operator as a script would, and compares what Blender evaluates
with the weights the vocalip CLI writes for the same line.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import bpy

ZIP, VOCALIP, WAV, TXT = sys.argv[sys.argv.index("--") + 1:][:4]
SELECTED = sys.argv[sys.argv.index("--") + 5:]
TOLERANCE = 0.01
FPS = 24


def reference_weights(wav, text_file=TXT):
    """What the CLI itself says for the line (text_file None: from the voice alone): the add-on's keys must follow it."""
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "weights.json")
        text = ["--text-file", text_file] if text_file else []
        subprocess.run([VOCALIP, "animate", wav, *text, "--fps", str(FPS), "-q", "-o", out], check=True)
        with open(out, encoding="utf-8") as file:
            return json.load(file)


def run_operator():
    """(result, error message): an operator's ERROR report reaches a script as RuntimeError("Error: ...")."""
    try:
        return bpy.ops.vocalip.lip_sync(), ""
    except RuntimeError as error:
        return {"CANCELLED"}, str(error)


def empty_scene():
    scene = bpy.context.scene
    for collection in (bpy.data.objects, bpy.data.meshes, bpy.data.actions, bpy.data.sounds, bpy.data.texts):
        for datablock in list(collection):
            collection.remove(datablock)
    scene.sequence_editor_clear()
    scene.render.fps, scene.render.fps_base = FPS, 1.0
    settings = scene.vocalip
    for name in ("sound_file", "sound_strip", "text", "text_file", "message", "model"):
        setattr(settings, name, "")
    settings.text_block = None
    settings.sound_source, settings.text_source, settings.interpolation = "FILE", "FILE", "LINEAR"
    settings.tolerance, settings.start_frame = TOLERANCE, 1
    bpy.context.preferences.addons["vocalip_blender"].preferences.cli_path = VOCALIP
    return scene


def mesh_with_shape_keys(names, object_name="Face"):
    mesh = bpy.data.meshes.new(object_name)
    mesh.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [(0, 1, 2)])
    obj = bpy.data.objects.new(object_name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    if names:
        obj.shape_key_add(name="Basis")
        for name in names:
            obj.shape_key_add(name=name)
    return obj


def vocalip_actions():
    return [a for a in bpy.data.actions if a.get("vocalip_line") is not None]


def strips(obj):
    return [s for track in obj.data.shape_keys.animation_data.nla_tracks for s in track.strips]


class AddonTest(unittest.TestCase):
    maxDiff = None

    def setUp(self):
        self.scene = empty_scene()
        self.folder = tempfile.mkdtemp(prefix="vocalip-blender-test-")

    def tearDown(self):
        shutil.rmtree(self.folder, ignore_errors=True)

    def line_from_file(self, wav=WAV, start=1):
        settings = self.scene.vocalip
        settings.sound_source, settings.sound_file, settings.start_frame = "FILE", wav, start
        settings.text_source, settings.text_file = "FILE", TXT

    def assert_follows(self, obj, reference, start, targets, reduced=True):
        """Every frame of each F-curve, and the shape key Blender evaluates through the NLA at scene frames."""
        action = vocalip_actions()[0]
        for target, shape_key in targets.items():
            curve = action.fcurves.find(f'key_blocks["{shape_key}"].value')
            self.assertIsNotNone(curve, shape_key)
            values = reference["weights"][target]
            worst = max(abs(curve.evaluate(f) - v) for f, v in enumerate(values))
            self.assertLessEqual(worst, TOLERANCE, shape_key)
            if reduced:
                self.assertLess(len(curve.keyframe_points), len(values) / 2, f"{shape_key}: the keys are not reduced")
        frames = len(reference["weights"]["a"])
        for frame in range(0, frames, 7):
            self.scene.frame_set(start + frame)
            for target, shape_key in targets.items():
                value = obj.data.shape_keys.key_blocks[shape_key].value
                self.assertAlmostEqual(value, reference["weights"][target][frame], delta=TOLERANCE,
                                       msg=f"{shape_key} at scene frame {start + frame}")

    def test_linear_keys_follow_the_cli_weights_at_every_frame(self):
        obj = mesh_with_shape_keys(["A", "I", "U", "E", "O", "Blink"])
        self.line_from_file(start=11)
        result, error = run_operator()
        self.assertEqual(result, {"FINISHED"}, error)
        reference = reference_weights(WAV)
        self.assertEqual(len(vocalip_actions()), 1)
        self.assertEqual({p.interpolation for c in vocalip_actions()[0].fcurves for p in c.keyframe_points}, {"LINEAR"})
        self.assert_follows(obj, reference, 11, {t: t.upper() for t in "aiueo"})
        (strip,) = strips(obj)
        self.assertEqual(strip.frame_start, 11)
        # Outside the line the NLA leaves the mouth alone; Blink was never keyed.
        self.scene.frame_set(5)
        self.assertEqual(obj.data.shape_keys.key_blocks["A"].value, 0)
        self.assertEqual(len(vocalip_actions()[0].fcurves), 5)
        # The picked file became the sequencer's sound strip at the start frame.
        (sound,) = self.scene.sequence_editor.sequences_all
        self.assertEqual((sound.type, sound.frame_start), ("SOUND", 11))
        self.assertEqual(bpy.path.abspath(sound.sound.filepath), WAV)
        self.assertIn("keyed 'hello' on Face", self.scene.vocalip.message)

    def test_bezier_keys_stay_within_the_tolerance(self):
        obj = mesh_with_shape_keys(["A", "I", "U", "E", "O"])
        self.line_from_file()
        self.scene.vocalip.interpolation = "BEZIER"
        result, error = run_operator()
        self.assertEqual(result, {"FINISHED"}, error)
        self.assertEqual({p.interpolation for c in vocalip_actions()[0].fcurves for p in c.keyframe_points}, {"BEZIER"})
        self.assert_follows(obj, reference_weights(WAV), 1, {t: t.upper() for t in "aiueo"})

    def test_running_a_line_again_replaces_its_keys_and_nothing_else(self):
        obj = mesh_with_shape_keys(["A", "I", "U", "E", "O", "Blink"])
        key = obj.data.shape_keys
        # The animator's own blink, on the shape keys' active action: it must survive every run.
        blink = bpy.data.actions.new("blinks")
        blink_curve = blink.fcurves.new('key_blocks["Blink"].value')
        blink_curve.keyframe_points.insert(3, 1.0)
        key.animation_data_create().action = blink
        other = os.path.join(self.folder, "other.wav")
        shutil.copy(WAV, other)
        self.line_from_file(start=1)
        self.assertEqual(run_operator()[0], {"FINISHED"})
        self.line_from_file(wav=other, start=400)
        self.assertEqual(run_operator()[0], {"FINISHED"})
        # hello again, later and with its text typed in instead of read from the file.
        self.line_from_file(start=200)
        with open(TXT, encoding="utf-8") as file:
            self.scene.vocalip.text_source, self.scene.vocalip.text = "FIELD", file.read().strip()
        result, error = run_operator()
        self.assertEqual(result, {"FINISHED"}, error)
        self.assertEqual(sorted(a["vocalip_line"] for a in vocalip_actions()), ["hello", "other"])
        self.assertEqual(sorted((s.name, s.frame_start) for s in strips(obj)), [("hello", 200), ("other", 400)])
        self.assertIs(key.animation_data.action, blink)
        self.assertEqual([tuple(p.co) for p in blink_curve.keyframe_points], [(3.0, 1.0)])
        sounds = sorted((s.name, s.frame_start) for s in self.scene.sequence_editor.sequences_all)
        self.assertEqual(sounds, [("hello", 200), ("other", 400)])
        for action in vocalip_actions():
            self.assertEqual(len(action.fcurves), 5)

    def test_mmd_vroid_and_vrm_names_are_found_and_a_picked_shape_key_wins(self):
        for names in (["あ", "い", "う", "え", "お"], ["Fcl_MTH_A", "Fcl_MTH_I", "Fcl_MTH_U", "Fcl_MTH_E", "Fcl_MTH_O"],
                      ["aa", "ih", "ou", "ee", "oh"]):
            empty_scene()
            obj = mesh_with_shape_keys(["Fcl_ALL_Neutral"] + names)
            self.assertEqual(bpy.ops.vocalip.find_mouth_shapes(), {"FINISHED"})
            self.assertEqual([getattr(obj.vocalip_mouth, t) for t in "aiueo"], names)
        # The MMD mesh keyed from a strip already in the sequencer: its frame and its name are the line's.
        empty_scene()
        obj = mesh_with_shape_keys(["あ", "い", "う", "え", "お", "Smile"])
        obj.vocalip_mouth.a = "Smile"
        editor = self.scene.sequence_editor_create()
        editor.sequences.new_sound("line 12", WAV, 3, 50)
        settings = self.scene.vocalip
        settings.sound_source, settings.sound_strip = "STRIP", "line 12"
        settings.text_source, settings.text_file = "FILE", TXT
        result, error = run_operator()
        self.assertEqual(result, {"FINISHED"}, error)
        self.assertEqual(len(editor.sequences_all), 1)
        self.assertEqual(vocalip_actions()[0]["vocalip_line"], "line 12")
        self.assert_follows(obj, reference_weights(WAV), 50, {"a": "Smile", "i": "い", "u": "う", "e": "え", "o": "お"})

    def assert_fails_cleanly(self, expected):
        result, error = run_operator()
        self.assertEqual(result, {"CANCELLED"})
        self.assertIn(expected, error)
        self.assertNotIn("Traceback", error)
        self.assertNotIn("unexpectedly", error)
        self.assertTrue(self.scene.vocalip.message_is_error)
        self.assertIn(expected, self.scene.vocalip.message)
        self.assertEqual(vocalip_actions(), [])
        return self.scene.vocalip.message

    def test_a_missing_cli_is_a_message(self):
        mesh_with_shape_keys(["A", "I", "U", "E", "O"])
        self.line_from_file()
        prefs = bpy.context.preferences.addons["vocalip_blender"].preferences
        prefs.cli_path = os.path.join(self.folder, "no-vocalip")
        self.assert_fails_cleanly("the vocalip program set in the add-on's preferences was not found")
        prefs.cli_path = ""
        path = os.environ["PATH"]
        os.environ["PATH"] = self.folder
        try:
            self.assert_fails_cleanly("the vocalip program is not on PATH")
        finally:
            os.environ["PATH"] = path

    def test_a_mesh_without_mouth_shape_keys_is_a_message_listing_its_shape_keys(self):
        mesh_with_shape_keys([], "Plain")
        self.line_from_file()
        self.assert_fails_cleanly("mesh 'Plain' has no shape keys")
        empty_scene()
        mesh_with_shape_keys(["Smile", "Blink"], "Odd")
        self.line_from_file()
        message = self.assert_fails_cleanly("mesh 'Odd' has no shape keys that vocalip knows")
        self.assertIn("its shape keys: Basis, Smile, Blink", message)

    def test_a_failing_vocalip_run_shows_its_error(self):
        mesh_with_shape_keys(["A", "I", "U", "E", "O"])
        broken = os.path.join(self.folder, "broken.wav")
        with open(broken, "w") as file:
            file.write("not audio")
        self.line_from_file(wav=broken)
        message = self.assert_fails_cleanly("not an audio file that can be read")
        self.assertFalse(message.startswith("vocalip: "))
        self.assertIsNone(self.scene.sequence_editor)  # no sound strip for a line that was not keyed

    def test_missing_inputs_are_messages(self):
        mesh_with_shape_keys(["A", "I", "U", "E", "O"])
        self.line_from_file(wav=os.path.join(self.folder, "gone.wav"))
        self.assert_fails_cleanly("sound file not found")
        self.line_from_file()
        self.scene.vocalip.text_source = "FIELD"
        self.assert_fails_cleanly("no text")
        self.scene.vocalip.text_source = "TEXT_BLOCK"
        self.assert_fails_cleanly("no text block picked")
        self.scene.vocalip.sound_source = "STRIP"
        self.assert_fails_cleanly("no sound strip picked")

    def test_the_text_can_come_from_a_text_block(self):
        obj = mesh_with_shape_keys(["A", "I", "U", "E", "O"])
        self.line_from_file()
        block = bpy.data.texts.new("hello.txt")
        with open(TXT, encoding="utf-8") as file:
            block.from_string(file.read())
        self.scene.vocalip.text_source, self.scene.vocalip.text_block = "TEXT_BLOCK", block
        result, error = run_operator()
        self.assertEqual(result, {"FINISHED"}, error)
        self.assert_follows(obj, reference_weights(WAV), 1, {t: t.upper() for t in "aiueo"})

    def test_a_background_run_reports_vocalips_progress_and_can_be_cancelled(self):
        # What the modal operator polls from its timer to show progress in the status bar.
        from vocalip_blender import cli
        run = cli.Run(VOCALIP, WAV, FPS, text_file=TXT)
        waited = 0.0
        while not run.poll() and waited < 120:
            time.sleep(0.05)
            waited += 0.05
        weights = run.result()
        self.assertEqual((run.stage, run.progress), ("aligning", 1.0))
        self.assertEqual(weights["weights"], reference_weights(WAV)["weights"])
        cancelled = cli.Run(VOCALIP, WAV, FPS, text_file=TXT)
        folder = cancelled._folder.name
        cancelled.cancel()
        self.assertFalse(os.path.exists(folder))

    def test_without_text_the_phones_are_recognised_from_the_voice(self):
        obj = mesh_with_shape_keys(["A", "I", "U", "E", "O"])
        self.line_from_file()
        self.scene.vocalip.text_source = "NONE"
        result, error = run_operator()
        self.assertEqual(result, {"FINISHED"}, error)
        self.assertIn("English phones are recognised from the voice alone", self.scene.vocalip.message)
        self.assertFalse(self.scene.vocalip.message_is_error)
        reference = reference_weights(WAV, text_file=None)
        self.assertTrue(reference["recognised"])
        # Recognised phones jump more than aligned ones: fewer frames fall on straight lines, so no bound on the keys.
        self.assert_follows(obj, reference, 1, {t: t.upper() for t in "aiueo"}, reduced=False)

    def test_the_addon_is_the_cli_version(self):
        import vocalip_blender
        version = subprocess.run([VOCALIP, "--version"], capture_output=True, text=True, check=True).stdout.split()[-1]
        self.assertEqual(".".join(map(str, vocalip_blender.bl_info["version"])), version)


def main():
    bpy.ops.preferences.addon_install(filepath=ZIP)
    bpy.ops.preferences.addon_enable(module="vocalip_blender")
    loader = unittest.TestLoader()
    if SELECTED:
        suite = unittest.TestSuite(loader.loadTestsFromName(name, sys.modules[__name__]) for name in SELECTED)
    else:
        suite = loader.loadTestsFromTestCase(AddonTest)
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    sys.exit(0 if result.wasSuccessful() else 1)


main()
