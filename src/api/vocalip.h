/* vocalip: lip-sync animation from speech, as a C library (libvocalip.so; pkg-config vocalip).
 *
 * An utterance (audio and its transcript, audio alone, or text alone) becomes the weights over time of five vowel
 * mouth shapes, a i u e o (VRM aa ih ou ee oh, MMD あいうえお), exactly as `vocalip animate` makes them; a live
 * stream of 16 kHz audio becomes frames as `vocalip stream` makes them. Animations are written in any of the
 * command line's formats (JSON, CSV, VMD, Live2D motion3, Rhubarb cues, VRM Animation, label files).
 *
 *   vocalip_context* vocalip = vocalip_context_new(NULL, error, sizeof error);   // NULL: the built-in model
 *   vocalip_params params = vocalip_default_params();
 *   params.text = "Hello there, how are you?";
 *   vocalip_animation* animation = vocalip_animate_file(vocalip, "line.wav", &params);
 *   if (!animation) fprintf(stderr, "%s\n", vocalip_last_error(vocalip));
 *   float w[VOCALIP_TARGETS];
 *   for (size_t k = 0; k < vocalip_animation_frames(animation); ++k) vocalip_animation_weights(animation, k, w);
 *   vocalip_animation_save(vocalip, animation, "line.vmd", NULL);
 *   vocalip_animation_free(animation);
 *   vocalip_context_free(vocalip);
 *
 * Errors: a function that fails returns NULL (or -1) and leaves a one-line reason, what is wrong and what to do,
 * in vocalip_last_error() of its context; nothing is half-written. No function aborts or throws.
 * Threads: a context holds its own acoustic models and is used by one thread at a time; give each thread its own
 * (the built-in model is shared by all). Animations are read-only data and may be read from any thread.
 * Strings are UTF-8. Times are seconds; frame k of an animation lies at k / fps. */
#ifndef VOCALIP_H
#define VOCALIP_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define VOCALIP_API __attribute__((visibility("default")))

/* The mouth shapes, in the order of every weight array. */
enum { VOCALIP_A = 0, VOCALIP_I = 1, VOCALIP_U = 2, VOCALIP_E = 3, VOCALIP_O = 4, VOCALIP_TARGETS = 5 };

typedef struct vocalip_context vocalip_context;
typedef struct vocalip_animation vocalip_animation;
typedef struct vocalip_stream vocalip_stream;

/* "0.1.0" */
VOCALIP_API const char* vocalip_version(void);

/* A context with the unit model of model_path (a file of `vocalip train`), or the built-in model when NULL. On
 * failure NULL, and the reason in error (at most error_size bytes with its terminating zero; error may be NULL). */
VOCALIP_API vocalip_context* vocalip_context_new(const char* model_path, char* error, size_t error_size);
VOCALIP_API void vocalip_context_free(vocalip_context* context);

/* Why the last failed call on this context failed (one line); "" when the last call succeeded. Valid until the next
 * call on the context. */
VOCALIP_API const char* vocalip_last_error(const vocalip_context* context);

typedef struct {
  const char* text; /* the transcript; NULL or "": the phones are recognised from the voice alone */
  const char* lang; /* "en", "ja" or "auto" (NULL: auto, Japanese when the text has kana or kanji; without a text,
                       auto recognises English phones) */
  double fps;       /* frames per second of the animation (and of a stream), 1 to 240 */
  /* Called as an animate call works, on its thread: done from 0 to 1, about every 5 s of audio and at the end.
   * Return nonzero to stop: the call then fails with "cancelled". NULL: none. user is handed to it. */
  int (*progress)(double done, void* user);
  void* user;
} vocalip_params;

/* text NULL, lang "auto", fps 30, no progress. */
VOCALIP_API vocalip_params vocalip_default_params(void);

/* An audio file (anything libsndfile reads: WAV, FLAC, OGG, ..., any rate and channels). audio_path NULL: timing
 * from params->text alone. NULL on failure (vocalip_last_error). */
VOCALIP_API vocalip_animation* vocalip_animate_file(vocalip_context* context, const char* audio_path,
                                                    const vocalip_params* params);
/* Audio in memory: frames of interleaved float samples in [-1, 1], any channel count and sample rate. */
VOCALIP_API vocalip_animation* vocalip_animate_samples(vocalip_context* context, const float* samples, size_t frames,
                                                       int channels, int sample_rate, const vocalip_params* params);
VOCALIP_API void vocalip_animation_free(vocalip_animation* animation);

VOCALIP_API size_t vocalip_animation_frames(const vocalip_animation* animation);
VOCALIP_API double vocalip_animation_fps(const vocalip_animation* animation);
/* The audio's length (without audio: the timeline's end). */
VOCALIP_API double vocalip_animation_duration(const vocalip_animation* animation);
/* Frame k's weights, each in [0, 1], into weights[VOCALIP_TARGETS]. 0, or -1 when k is not a frame. */
VOCALIP_API int vocalip_animation_weights(const vocalip_animation* animation, size_t frame, float* weights);
/* Frame k's estimated lip opening in the model's units (width: spread +, rounded -; height 0 closed, about 1 a
 * wide-open vowel). 0, or -1 when k is not a frame. */
VOCALIP_API int vocalip_animation_lip(const vocalip_animation* animation, size_t frame, float* width, float* height);
/* A one-line warning where `vocalip animate` warns (the audio matches the transcript poorly; without a transcript,
 * narrow-band audio, or sound mostly not heard as speech), else "". */
VOCALIP_API const char* vocalip_animation_warning(const vocalip_animation* animation);
/* The phone timeline: how many phones, and phone i's name (ARPAbet, Julius phonemes for Japanese, "sil" for a
 * pause) with its start and end (either may be NULL). NULL when i is not a phone. */
VOCALIP_API size_t vocalip_animation_phones(const vocalip_animation* animation);
VOCALIP_API const char* vocalip_animation_phone(const vocalip_animation* animation, size_t i, double* start, double* end);

/* Writes the animation to path, replacing it whole or not at all. format: "json", "csv", "vmd", "live2d",
 * "rhubarb-json", "rhubarb-tsv", "lab", "textgrid" or "vrma"; NULL or "": the one path's extension names
 * (.json .csv .vmd .motion3.json .vrma .lab .TextGrid). 0, or -1 (vocalip_last_error). */
VOCALIP_API int vocalip_animation_save(vocalip_context* context, const vocalip_animation* animation, const char* path,
                                       const char* format);

/* Live: 16 kHz mono audio in pieces of any size, frames out as soon as the audio to their time plus the look-ahead
 * is in (as `vocalip stream`). lookahead: seconds, 0 to 2 (0.15 is `vocalip stream`'s). The context must outlive
 * the stream, and the stream is used by the context's thread. */
typedef struct {
  double time;                    /* seconds: frame index / fps */
  float weights[VOCALIP_TARGETS]; /* a i u e o, in [0, 1] */
  float width, height;            /* the estimated lip opening, as vocalip_animation_lip */
} vocalip_frame;

VOCALIP_API vocalip_stream* vocalip_stream_new(vocalip_context* context, const vocalip_params* params, double lookahead);
/* The next samples (16 kHz mono, signed 16 bit). Returns how many frames are ready to read, or -1. */
VOCALIP_API int vocalip_stream_push(vocalip_stream* stream, const int16_t* samples, size_t count);
/* The audio has ended: the rest of the frames become ready. Returns how many are ready, or -1. Once. */
VOCALIP_API int vocalip_stream_finish(vocalip_stream* stream);
/* Without a transcript: what `vocalip stream` warns of once it has heard the first 3 s (narrow-band audio; sound
 * mostly not heard as speech), one line, "; " between two; "" while there is none (and always with a transcript). */
VOCALIP_API const char* vocalip_stream_warning(const vocalip_stream* stream);
/* Takes up to max ready frames, in order, into frames; returns how many it took. */
VOCALIP_API size_t vocalip_stream_read(vocalip_stream* stream, vocalip_frame* frames, size_t max);
VOCALIP_API void vocalip_stream_free(vocalip_stream* stream);

#ifdef __cplusplus
}
#endif

#endif /* VOCALIP_H */
