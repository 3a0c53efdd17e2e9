"""From the panel's settings to what one run needs: the mesh's mouth shapes, the sound, the text, the frames.
Every problem is a VocalipError whose message says what is wrong and what to do."""

import os
from dataclasses import dataclass, field

import bpy

from . import morphs
from .cli import VocalipError


@dataclass
class LineJob:
    obj: object
    shape_keys: dict  # target -> shape key name
    missing_targets: list
    line: str  # the line's name: its sound strip's, or its sound file's without the extension
    audio: str
    start_frame: int
    sound_from_file: bool
    text: str = None
    text_file: str = None
    notes: list = field(default_factory=list)


def shape_key_list(names, limit=12):
    shown = ", ".join(names[:limit])
    return shown + (f" and {len(names) - limit} more" if len(names) > limit else "")


def mouth_shapes(obj):
    """target -> shape key of obj: the panel's choice where one is set, else found from vocalip's table."""
    key = obj.data.shape_keys
    if key is None or not key.key_blocks:
        raise VocalipError(f"mesh '{obj.name}' has no shape keys: add one for each mouth shape a i u e o "
                           f"(named e.g. {morphs.example_names(count=3)})")
    names = [block.name for block in key.key_blocks]
    found = morphs.find_vowel_keys(names)
    chosen = {}
    for target in morphs.TARGETS:
        picked = getattr(obj.vocalip_mouth, target)
        if picked and picked not in names:
            raise VocalipError(f"the shape key '{picked}' set for '{target}' is not on mesh '{obj.name}'; "
                               f"its shape keys: {shape_key_list(names)}")
        if picked or target in found:
            chosen[target] = picked or found[target]
    if not chosen:
        raise VocalipError(f"mesh '{obj.name}' has no shape keys that vocalip knows as mouth shapes "
                           f"({morphs.example_names(count=4)}, ...); its shape keys: {shape_key_list(names)}; "
                           "pick them under Mouth shapes")
    return chosen


def sound_of(scene, settings):
    """(audio path, line name, start frame, from a file?)"""
    if settings.sound_source == "STRIP":
        editor = scene.sequence_editor
        strip = editor.sequences_all.get(settings.sound_strip) if editor and settings.sound_strip else None
        if strip is None:
            raise VocalipError("no sound strip picked: pick one of the sequencer's sound strips, or a sound file")
        if strip.type != "SOUND" or strip.sound is None:
            raise VocalipError(f"strip '{strip.name}' is not a sound strip: pick a sound strip")
        if strip.sound.packed_file is not None:
            raise VocalipError(f"the sound of strip '{strip.name}' is packed into the .blend, which vocalip cannot "
                               "read: unpack it (File > External Data > Unpack Resources) or pick the file")
        path = bpy.path.abspath(strip.sound.filepath)
        # frame_start is where the sound's first sample plays, even when the strip's visible start is trimmed.
        return path, strip.name, int(round(strip.frame_start)), False
    if not settings.sound_file:
        raise VocalipError("no sound file picked: pick the line's audio file (WAV, FLAC, OGG)")
    path = bpy.path.abspath(settings.sound_file)
    return path, os.path.splitext(os.path.basename(path))[0], settings.start_frame, True


def text_of(settings):
    """(text, text file): what is said, typed or in a text block, or a file for vocalip to read; neither for none."""
    if settings.text_source == "NONE":
        return None, None
    if settings.text_source == "TEXT_BLOCK":
        if settings.text_block is None:
            raise VocalipError("no text block picked: pick the text block that holds what is said")
        text = settings.text_block.as_string()
        if not text.strip():
            raise VocalipError(f"text block '{settings.text_block.name}' is empty: write what is said in it")
        return text, None
    if settings.text_source == "FILE":
        if not settings.text_file:
            raise VocalipError("no text file picked: pick the UTF-8 file that holds what is said")
        path = bpy.path.abspath(settings.text_file)
        if not os.path.isfile(path):
            raise VocalipError(f"text file not found: '{path}'; check the path")
        return None, path
    if not settings.text.strip():
        raise VocalipError("no text: type what is said in the sound, or pick a text block or a text file")
    return settings.text, None


def line_job(context):
    obj = context.object
    if obj is None or obj.type != "MESH":
        raise VocalipError("no mesh selected: select the mesh whose shape keys make the mouth")
    shape_keys = mouth_shapes(obj)
    audio, line, start_frame, from_file = sound_of(context.scene, context.scene.vocalip)
    if not os.path.isfile(audio):
        raise VocalipError(f"sound file not found: '{audio}'; check the path")
    text, text_file = text_of(context.scene.vocalip)
    missing = [t for t in morphs.TARGETS if t not in shape_keys]
    return LineJob(obj, shape_keys, missing, line, audio, start_frame, from_file, text, text_file)


def scene_fps(scene):
    return scene.render.fps / scene.render.fps_base


def ensure_sound_strip(scene, job, frames):
    """The picked sound file as a strip at the start frame: the strip already made for it is moved there,
    else one is added on the lowest channel free over the line's frames."""
    editor = scene.sequence_editor or scene.sequence_editor_create()
    for strip in editor.sequences_all:
        if strip.type == "SOUND" and strip.sound and bpy.path.abspath(strip.sound.filepath) == job.audio:
            strip.frame_start = job.start_frame
            return strip
    end = job.start_frame + frames
    busy = {s.channel for s in editor.sequences_all if s.frame_final_start < end and s.frame_final_end > job.start_frame}
    channel = next(c for c in range(1, 129) if c not in busy)
    return editor.sequences.new_sound(job.line, job.audio, channel, job.start_frame)
