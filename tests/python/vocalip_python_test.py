"""integrations/python/vocalip.py on the real library: what Python gets is what `vocalip animate` writes.

usage: vocalip_python_test.py BUILD_DIR SOURCE_DIR
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest
import wave
from array import array

BUILD, SOURCE = sys.argv.pop(1), sys.argv.pop(1)
os.environ["VOCALIP_LIBRARY"] = os.path.join(BUILD, "libvocalip.so")
sys.path.insert(0, os.path.join(SOURCE, "integrations", "python"))
import vocalip  # noqa: E402

AUDIO = os.path.join(BUILD, "examples", "hello.wav")
TEXT_FILE = os.path.join(SOURCE, "examples", "hello.txt")
with open(TEXT_FILE, encoding="utf-8") as f:
    TEXT = f.read().strip()


def cli_animate(output, *options):
    subprocess.run([os.path.join(BUILD, "vocalip"), "animate", AUDIO, *options, "-q", "-o", output], check=True)


class PythonBinding(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.lips = vocalip.Context()

    def tearDown(self):
        self.lips.close()
        self.dir.cleanup()

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def test_weights_are_the_command_lines(self):
        animation = self.lips.animate(AUDIO, text=TEXT)
        cli_animate(self.path("cli.json"), "--text-file", TEXT_FILE)
        with open(self.path("cli.json"), encoding="utf-8") as f:
            expected = json.load(f)
        self.assertEqual(animation.fps, expected["fps"])
        self.assertEqual(len(animation.weights), len(expected["weights"]["a"]))
        for t, name in enumerate(vocalip.TARGETS):
            for k, w in enumerate(expected["weights"][name]):
                self.assertAlmostEqual(animation.weights[k][t], w, delta=0.6e-4)
        self.assertEqual([p[0] for p in animation.phones], [p["phone"] for p in expected["phonemes"]])
        self.assertEqual(animation.warning, "")
        animation.save(self.path("py.vmd"))
        cli_animate(self.path("cli.vmd"), "--text-file", TEXT_FILE)
        with open(self.path("py.vmd"), "rb") as a, open(self.path("cli.vmd"), "rb") as b:
            self.assertEqual(a.read(), b.read())

    def test_samples_from_python_give_what_the_file_gives(self):
        with wave.open(AUDIO) as w:
            rate, channels = w.getframerate(), w.getnchannels()
            pcm = array("h", w.readframes(w.getnframes()))
        samples = [v / 32768.0 for v in pcm]
        from_samples = self.lips.animate_samples(samples, rate, channels, text=TEXT)
        from_file = self.lips.animate(AUDIO, text=TEXT)
        self.assertEqual(len(from_samples.weights), len(from_file.weights))
        for a, b in zip(from_samples.weights, from_file.weights):
            for x, y in zip(a, b):
                self.assertEqual(x, y)

    def test_progress_and_cancel(self):
        done = []
        self.lips.animate(AUDIO, text=TEXT, progress=done.append)
        self.assertGreaterEqual(len(done), 3)
        self.assertEqual(done, sorted(done))
        self.assertEqual(done[-1], 1.0)
        with self.assertRaisesRegex(vocalip.Error, "cancelled"):
            self.lips.animate(AUDIO, text=TEXT, progress=lambda d: True)

    def test_text_alone_and_errors(self):
        animation = self.lips.animate(text="こんにちは")
        self.assertEqual(animation.phones[1][0], "k")
        self.assertAlmostEqual(animation.duration, animation.phones[-1][2])
        with self.assertRaisesRegex(vocalip.Error, "/no/such.wav"):
            self.lips.animate("/no/such.wav")
        with self.assertRaisesRegex(vocalip.Error, "unknown language 'fr'"):
            self.lips.animate(AUDIO, text=TEXT, lang="fr")
        with self.assertRaisesRegex(vocalip.Error, "mp4"):
            animation.save(self.path("x.json"), "mp4")
        self.assertFalse(os.path.exists(self.path("x.json")))
        with self.assertRaisesRegex(vocalip.Error, "broken"):
            with open(self.path("broken.vocalip"), "w") as f:
                f.write("not a model")
            vocalip.Context(self.path("broken.vocalip"))


if __name__ == "__main__":
    unittest.main()
