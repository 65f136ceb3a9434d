#!/bin/sh
# Writes the libFuzzer dictionary of the scene format to stdout: every
# name in the loader's key and value lists (the string arrays of
# src/scene*.c and src/model.c, the one place they are defined) as a JSON string, then the
# JSON tokens and the section headers of a fuzz input (fuzz.h).
# Usage: scene_dict.sh SRC_DIR
set -eu
awk '
    /const char \*const [A-Za-z_]+(\[[^]]*\])+ *= *\{/ { on = 1 }
    on {
        line = $0
        while (match(line, /"[^"]*"/)) {
            s = substr(line, RSTART + 1, RLENGTH - 2)
            if (!(s in seen)) { seen[s] = 1; printf "\"\\\"%s\\\"\"\n", s }
            line = substr(line, RSTART + RLENGTH)
        }
        if ($0 ~ /\};/) on = 0
    }
' "$1"/scene*.c "$1"/model.c
cat <<'TOKENS'
"{"
"}"
"["
"]"
":"
","
"true"
"false"
"null"
"1e308"
"-0"
"//"
"/*"
"*/"
"\"#fff\""
"\"#0a0b0c\""
"\x0a%%file "
"\x0a%%set\x0a"
"a.json"
"m.obj"
"m.ply"
"t.png"
"t.exr"
"render.width="
"objects.0.mesh="
"materials."
TOKENS
