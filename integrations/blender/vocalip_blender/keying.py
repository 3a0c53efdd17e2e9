"""Keys a mesh's vowel shape keys from vocalip's weights: one action per line, placed by an NLA strip.

A line's action holds its keys from action frame 0 (the first sample of the audio); its strip starts at the
line's start frame, so moving a line in time is moving its strip. The action is found again by the line and
the object it was made for (custom properties, not its name, which Blender may have suffixed), so running the
same line again replaces its keys and its strip and touches nothing else: other lines, other shape keys, other
objects.
"""

import bpy

from . import keyframes

TRACK_NAME = "vocalip"
# float32 keeps a weight to about 6e-8: the margin keeps the stored curve within the tolerance, as the exporters do.
FLOAT_MARGIN = 1e-6


def line_action(key, line):
    for action in bpy.data.actions:
        if action.get("vocalip_line") == line and action.get("vocalip_key") == key.name:
            return action
    return None


def remove_strips_of(key, action):
    for track in list(key.animation_data.nla_tracks):
        for strip in list(track.strips):
            if strip.action == action:
                track.strips.remove(strip)


def place_strip(key, action, line, start_frame):
    """A strip of action at start_frame on the first vocalip track where it fits, else on a new one."""
    name = line[:60]
    for track in key.animation_data.nla_tracks:
        if track.name.startswith(TRACK_NAME):
            try:
                strip = track.strips.new(name, int(start_frame), action)
                break
            except RuntimeError:  # overlaps another line's strip on this track
                continue
    else:
        track = key.animation_data.nla_tracks.new()
        track.name = TRACK_NAME
        strip = track.strips.new(name, int(start_frame), action)
    strip.name = name  # strips.new names the strip after its action
    # Outside its line a strip leaves the mouth alone (the default would hold the first strip's pose for ever).
    strip.extrapolation = "NOTHING"
    strip.blend_type = "REPLACE"
    return strip


def set_curve(action, data_path, values, tolerance, interpolation):
    """An F-curve of action that passes within tolerance of values[frame] at every frame 0, 1, ..."""
    curve = action.fcurves.find(data_path) or action.fcurves.new(data_path)
    curve.keyframe_points.clear()
    kept = keyframes.keyframes_within(values, max(0.0, tolerance - FLOAT_MARGIN))
    curve.keyframe_points.add(len(kept))
    curve.keyframe_points.foreach_set("co", [c for k in kept for c in (float(k), values[k])])
    for point in curve.keyframe_points:
        point.interpolation = interpolation
        point.handle_left_type = point.handle_right_type = "AUTO_CLAMPED"
    curve.update()
    if interpolation == "BEZIER":
        refine_bezier(curve, values, tolerance - FLOAT_MARGIN, set(kept))
    return curve


def refine_bezier(curve, values, tolerance, keyed):
    """The keys were chosen for straight lines; Bezier segments bulge between them. Add the frames where the
    curve strays beyond the tolerance as keys until none does (at worst every frame is a key, and a curve
    through every sample is exact there)."""
    while True:
        strays = [f for f in range(len(values)) if f not in keyed and abs(curve.evaluate(f) - values[f]) > tolerance]
        if not strays:
            return
        for frame in strays:
            point = curve.keyframe_points.insert(frame, values[frame], options={"FAST"})
            point.interpolation = "BEZIER"
            point.handle_left_type = point.handle_right_type = "AUTO_CLAMPED"
            keyed.add(frame)
        curve.update()


def key_line(obj, line, weights, shape_keys, start_frame, tolerance, interpolation):
    """Keys obj's shape keys (target -> shape key name) from vocalip's weights JSON; returns the action."""
    key = obj.data.shape_keys
    if key.animation_data is None:
        key.animation_data_create()
    action = line_action(key, line)
    if action is None:
        action = bpy.data.actions.new(f"{obj.name}: {line}"[:63])
        action.id_root = "KEY"
        action["vocalip_line"] = line
        action["vocalip_key"] = key.name
    else:
        remove_strips_of(key, action)
        for curve in list(action.fcurves):
            action.fcurves.remove(curve)
    for target, shape_key in shape_keys.items():
        values = [float(v) for v in weights["weights"][target]]
        if values:
            set_curve(action, f'key_blocks["{bpy.utils.escape_identifier(shape_key)}"].value', values, tolerance,
                      interpolation)
    # The NLA plays the strips only while no action is assigned directly; a line's action there would play
    # at frame 0 and hide every strip.
    if key.animation_data.action == action:
        key.animation_data.action = None
    place_strip(key, action, line, start_frame)
    return action
