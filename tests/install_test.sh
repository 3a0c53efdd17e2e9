#!/bin/sh
# The installed library as a user builds against it: `cmake --install` into a fresh prefix, examples/animate.c
# compiled with the flags of its pkg-config file alone, run on the bundled example; its output must be byte for byte
# what the installed `vocalip animate` writes, and the library must export the C API and nothing else.
# usage: install_test.sh BUILD_DIR SOURCE_DIR [CFLAGS] (a sanitizer build's library wants its flags in the program too)
set -eu
build=$1 source=$2 cflags=${3:-}
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
pc=$(dirname "$(find "$prefix" -name vocalip.pc)")
export PKG_CONFIG_PATH="$pc"
libdir=$(pkg-config --variable=libdir vocalip)
cc -Wall -Wextra -Werror $cflags "$source/examples/animate.c" $(pkg-config --cflags --libs vocalip) -o "$prefix/animate"
LD_LIBRARY_PATH="$libdir" "$prefix/animate" "$build/examples/hello.wav" "$source/examples/hello.txt" "$prefix/c.vmd" >"$prefix/out.txt"
grep -q "frames at 30 fps" "$prefix/out.txt"
"$prefix/bin/vocalip" animate "$build/examples/hello.wav" --text-file "$source/examples/hello.txt" -q -o "$prefix/cli.vmd"
cmp "$prefix/c.vmd" "$prefix/cli.vmd"
# A bad input: one line on stderr, exit 1, nothing written.
if LD_LIBRARY_PATH="$libdir" "$prefix/animate" /no/such.wav - "$prefix/bad.json" 2>"$prefix/err.txt"; then exit 1; fi
[ "$(wc -l <"$prefix/err.txt")" -eq 1 ] && grep -q "/no/such.wav" "$prefix/err.txt" && [ ! -e "$prefix/bad.json" ]
# The Python binding, installed beside the rest, reads the installed library.
if command -v python3 >/dev/null && [ -z "$cflags" ]; then
  VOCALIP_LIBRARY="$libdir/libvocalip.so.0" PYTHONPATH="$prefix/share/vocalip/python" \
    python3 -c "import vocalip; a = vocalip.Context().animate(text='hello'); assert len(a.weights) > 10, a.weights"
fi
# The C API alone is exported.
others=$(nm -D --defined-only "$libdir/libvocalip.so" | awk '{print $3}' | grep -v '^vocalip_' || true)
[ -z "$others" ] || { echo "libvocalip.so exports more than the C API:" $others >&2; exit 1; }
echo "installed library, header and pkg-config file work"
