"""vocalip from Python, through its C library (libvocalip.so, src/api/vocalip.h) with ctypes alone.

    import vocalip
    with vocalip.Context() as lips:                       # the built-in model; Context("anna.vocalip") for another
        animation = lips.animate("line.wav", text="Hello there, how are you?")
        print(animation.fps, len(animation.weights))       # weights: one (a, i, u, e, o) tuple a frame
        animation.save("line.vmd")

Errors raise vocalip.Error with the library's one-line reason. The library is found as $VOCALIP_LIBRARY, else
as libvocalip.so.0 on the loader's path.
"""
import ctypes
import os

TARGETS = ("a", "i", "u", "e", "o")


class Error(Exception):
    pass


_PROGRESS = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_double, ctypes.c_void_p)


class _Params(ctypes.Structure):  # vocalip_params, field for field
    _fields_ = [("text", ctypes.c_char_p), ("lang", ctypes.c_char_p), ("fps", ctypes.c_double),
                ("progress", _PROGRESS), ("user", ctypes.c_void_p)]


def _load():
    lib = ctypes.CDLL(os.environ.get("VOCALIP_LIBRARY", "libvocalip.so.0"))
    p, c_size, c_int, c_double = ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int, ctypes.c_double
    signatures = {
        "vocalip_version": (ctypes.c_char_p, []),
        "vocalip_context_new": (p, [ctypes.c_char_p, ctypes.c_char_p, c_size]),
        "vocalip_context_free": (None, [p]),
        "vocalip_last_error": (ctypes.c_char_p, [p]),
        "vocalip_animate_file": (p, [p, ctypes.c_char_p, ctypes.POINTER(_Params)]),
        "vocalip_animate_samples": (p, [p, ctypes.POINTER(ctypes.c_float), c_size, c_int, c_int, ctypes.POINTER(_Params)]),
        "vocalip_animation_free": (None, [p]),
        "vocalip_animation_frames": (c_size, [p]),
        "vocalip_animation_fps": (c_double, [p]),
        "vocalip_animation_duration": (c_double, [p]),
        "vocalip_animation_weights": (c_int, [p, c_size, ctypes.POINTER(ctypes.c_float)]),
        "vocalip_animation_warning": (ctypes.c_char_p, [p]),
        "vocalip_animation_phones": (c_size, [p]),
        "vocalip_animation_phone": (ctypes.c_char_p, [p, c_size, ctypes.POINTER(c_double), ctypes.POINTER(c_double)]),
        "vocalip_animation_save": (c_int, [p, p, ctypes.c_char_p, ctypes.c_char_p]),
    }
    for name, (result, arguments) in signatures.items():
        function = getattr(lib, name)
        function.restype, function.argtypes = result, arguments
    return lib


_lib = _load()
version = _lib.vocalip_version().decode()


def _params(text, lang, fps, progress):
    """The C parameters, and the callback object that must live as long as the call."""
    callback = _PROGRESS(lambda done, _user: 1 if progress(done) else 0) if progress else _PROGRESS()
    return _Params(text.encode() if text else None, lang.encode(), float(fps), callback, None), callback


class Animation:
    """Weights of the mouth shapes a frame (frame k at k / fps), the phone timeline and the warning, read once."""

    def __init__(self, context, handle):
        self._context, self._handle = context, handle
        lib = _lib
        self.fps = lib.vocalip_animation_fps(handle)
        self.duration = lib.vocalip_animation_duration(handle)
        row = (ctypes.c_float * len(TARGETS))()
        self.weights = []
        for k in range(lib.vocalip_animation_frames(handle)):
            lib.vocalip_animation_weights(handle, k, row)
            self.weights.append(tuple(row))
        self.phones = []
        start, end = ctypes.c_double(), ctypes.c_double()
        for i in range(lib.vocalip_animation_phones(handle)):
            name = lib.vocalip_animation_phone(handle, i, ctypes.byref(start), ctypes.byref(end))
            self.phones.append((name.decode(), start.value, end.value))
        self.warning = lib.vocalip_animation_warning(handle).decode()

    def save(self, path, format=None):
        """Writes the animation (json csv vmd live2d rhubarb-json rhubarb-tsv lab textgrid vrma; None: by extension)."""
        if _lib.vocalip_animation_save(self._context._handle, self._handle, os.fsencode(path),
                                       format.encode() if format else None) != 0:
            raise Error(self._context._error())

    def __del__(self):
        if getattr(self, "_handle", None):
            _lib.vocalip_animation_free(self._handle)
            self._handle = None


class Context:
    """The model and the acoustic models; one thread at a time."""

    def __init__(self, model_path=None):
        error = ctypes.create_string_buffer(512)
        self._handle = _lib.vocalip_context_new(os.fsencode(model_path) if model_path else None, error, len(error))
        if not self._handle:
            raise Error(error.value.decode())

    def _error(self):
        return _lib.vocalip_last_error(self._handle).decode()

    def animate(self, audio_path=None, text=None, lang="auto", fps=30, progress=None):
        """An audio file with its transcript; without text the phones are recognised; without audio, text alone.
        progress(done), done from 0 to 1, is called as it works; a true return value stops it (Error "cancelled")."""
        params, _callback = _params(text, lang, fps, progress)
        handle = _lib.vocalip_animate_file(self._handle, os.fsencode(audio_path) if audio_path else None,
                                           ctypes.byref(params))
        if not handle:
            raise Error(self._error())
        return Animation(self, handle)

    def animate_samples(self, samples, sample_rate, channels=1, text=None, lang="auto", fps=30, progress=None):
        """Interleaved float samples in [-1, 1] (any sequence of numbers); progress as animate's."""
        buffer = (ctypes.c_float * len(samples))(*samples)
        params, _callback = _params(text, lang, fps, progress)
        handle = _lib.vocalip_animate_samples(self._handle, buffer, len(samples) // channels, channels, sample_rate,
                                              ctypes.byref(params))
        if not handle:
            raise Error(self._error())
        return Animation(self, handle)

    def close(self):
        if self._handle:
            _lib.vocalip_context_free(self._handle)
            self._handle = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()
