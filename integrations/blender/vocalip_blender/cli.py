"""Runs the vocalip command line tool: `vocalip animate` with JSON progress, read back as weights per frame.

Nothing here imports bpy: a run is a child process whose stderr is read on a thread, so Blender's interface
can poll it from a timer (the modal operator) or wait for it (scripts and headless tests).
"""

import json
import os
import shutil
import subprocess
import tempfile
import threading


class VocalipError(Exception):
    """A failure to show the user as it is: one line that says what is wrong and what to do."""


def find_cli(configured_path):
    """The vocalip executable: the add-on preference if set, else vocalip on PATH."""
    if configured_path:
        path = os.path.abspath(os.path.expanduser(configured_path))
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path
        raise VocalipError(f"the vocalip program set in the add-on's preferences was not found: '{path}'; "
                           "fix the path in Preferences > Add-ons > vocalip")
    found = shutil.which("vocalip")
    if found is None:
        raise VocalipError("the vocalip program is not on PATH: install vocalip, or set its path in "
                           "Preferences > Add-ons > vocalip")
    return found


def animate_command(cli, audio, output, fps, lang="auto", text_file=None, model=None):
    command = [cli, "animate", audio, "--fps", repr(float(fps)), "--lang", lang, "--progress", "json", "-o", output]
    if text_file is not None:
        command += ["--text-file", text_file]
    if model:
        command += ["--model", model]
    return command


class Run:
    """One `vocalip animate` in the background. poll() tells whether it has ended; result() gives the weights
    or raises VocalipError with vocalip's own message."""

    def __init__(self, cli, audio, fps, lang="auto", text=None, text_file=None, model=None):
        self.progress = 0.0
        self.stage = "starting"
        self.warnings = []
        self._errors = []
        self._folder = tempfile.TemporaryDirectory(prefix="vocalip-")
        self._output = os.path.join(self._folder.name, "weights.json")
        if text is not None:
            # Through a file: a whole text block may be longer than one command-line argument can be.
            text_file = os.path.join(self._folder.name, "text.txt")
            with open(text_file, "w", encoding="utf-8") as file:
                file.write(text)
        command = animate_command(cli, audio, self._output, fps, lang, text_file, model)
        try:
            self._process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                             stderr=subprocess.PIPE, text=True, encoding="utf-8", errors="replace")
        except OSError as error:
            self._folder.cleanup()
            raise VocalipError(f"could not run vocalip ('{cli}'): {error.strerror}; check the path in "
                               "Preferences > Add-ons > vocalip") from None
        self._reader = threading.Thread(target=self._read_stderr, daemon=True)
        self._reader.start()

    def _read_stderr(self):
        for line in self._process.stderr:
            line = line.strip()
            if not line:
                continue
            try:
                event = json.loads(line)
            except ValueError:
                event = None
            if isinstance(event, dict) and event.get("event") == "progress":
                self.stage = str(event.get("stage", ""))
                self.progress = float(event.get("done", 0))
            elif isinstance(event, dict) and event.get("event") in ("warning", "note"):
                self.warnings.append(str(event.get(event["event"], "")))
            else:
                # vocalip's errors are one line: "vocalip: what is wrong; what to do".
                self._errors.append(line.removeprefix("vocalip: "))

    def poll(self):
        return self._process.poll() is not None

    def cancel(self):
        if self._process.poll() is None:
            self._process.kill()
        self._process.wait()
        self._reader.join()
        self._folder.cleanup()

    def result(self):
        """Waits for the end; the weights as vocalip's JSON output (fps, duration, targets, weights)."""
        code = self._process.wait()
        self._reader.join()
        try:
            if code != 0:
                message = self._errors[-1] if self._errors else f"vocalip stopped with exit code {code}"
                raise VocalipError(message)
            try:
                with open(self._output, encoding="utf-8") as file:
                    weights = json.load(file)
            except (OSError, ValueError) as error:
                raise VocalipError(f"vocalip wrote no readable weights ({error}); is it vocalip 0.1 or later?") from None
            return weights
        finally:
            self._folder.cleanup()
