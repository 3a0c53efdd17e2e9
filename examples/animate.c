/* The C library in one program: animate an utterance, print its frames, save it in the format -o names.
 *
 *   cc animate.c $(pkg-config --cflags --libs vocalip) -o animate
 *   ./animate line.wav line.txt line.vmd      # the transcript's file; "-" for none (the phones recognised)
 */
#include <stdio.h>
#include <stdlib.h>
#include <vocalip.h>

static char* read_text(const char* path) {
  FILE* file = fopen(path, "rb");
  if (!file) return NULL;
  char* text = malloc(1 << 20);
  size_t n = text ? fread(text, 1, (1 << 20) - 1, file) : 0;
  fclose(file);
  if (text) text[n] = 0;
  return text;
}

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s AUDIO TEXT_FILE|- OUTPUT\n", argv[0]);
    return 2;
  }
  char error[512];
  vocalip_context* vocalip = vocalip_context_new(NULL, error, sizeof error); /* the built-in model */
  if (!vocalip) {
    fprintf(stderr, "animate: %s\n", error);
    return 1;
  }
  vocalip_params params = vocalip_default_params();
  char* text = NULL;
  if (argv[2][0] != '-' || argv[2][1] != 0) {
    text = read_text(argv[2]);
    if (!text) {
      fprintf(stderr, "animate: cannot read the text file '%s'\n", argv[2]);
      vocalip_context_free(vocalip);
      return 1;
    }
    params.text = text;
  }
  int status = 1;
  vocalip_animation* animation = vocalip_animate_file(vocalip, argv[1], &params);
  if (!animation) {
    fprintf(stderr, "animate: %s\n", vocalip_last_error(vocalip));
  } else {
    if (vocalip_animation_warning(animation)[0]) fprintf(stderr, "animate: warning: %s\n", vocalip_animation_warning(animation));
    printf("%zu frames at %g fps, %zu phones\n", vocalip_animation_frames(animation), vocalip_animation_fps(animation),
           vocalip_animation_phones(animation));
    float w[VOCALIP_TARGETS];
    for (size_t k = 0; k < vocalip_animation_frames(animation); k += 15) {
      vocalip_animation_weights(animation, k, w);
      printf("%6.3f s  a %.2f  i %.2f  u %.2f  e %.2f  o %.2f\n", k / vocalip_animation_fps(animation), w[VOCALIP_A],
             w[VOCALIP_I], w[VOCALIP_U], w[VOCALIP_E], w[VOCALIP_O]);
    }
    if (vocalip_animation_save(vocalip, animation, argv[3], NULL) == 0)
      status = 0;
    else
      fprintf(stderr, "animate: %s\n", vocalip_last_error(vocalip));
    vocalip_animation_free(animation);
  }
  free(text);
  vocalip_context_free(vocalip);
  return status;
}
