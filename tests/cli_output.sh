#!/bin/sh
# The CLI's promise about its output path (README, "The CLI"; scene format,
# "Errors"): when the scene is refused or the image cannot be written, the
# exit status is 1, the message says why, and nothing is left at the output
# path (nor a temporary beside it). And what is there is never destroyed: a
# device or FIFO is written in place, a link followed, a mode kept, `-` is
# standard output. Device nodes are made here (root only), never in /dev.
#   cli_output.sh RASTER SOURCE_DIR CASE
# Exit 0: passed, 1: failed, 77: cannot run here (ctest reports it skipped).
. "$(dirname "$0")/cli_prelude.sh"

# expect_refusal MESSAGE_PART OUTPUT COMMAND...: status 1, MESSAGE_PART in
# stderr, nothing at OUTPUT and no temporary next to it.
expect_refusal() {
  message=$1 output=$2
  shift 2
  "$@" 2>"$work/stderr"
  status=$?
  cat "$work/stderr"
  [ "$status" -eq 1 ] || fail "exit status $status, expected 1"
  grep -qF -- "$message" "$work/stderr" || fail "stderr does not contain '$message'"
  [ ! -e "$output" ] || fail "$output exists"
  if ls "$(dirname "$output")" 2>/dev/null | grep -q '\.tmp-'; then fail "a temporary file was left behind"; fi
  echo "ok: $case_name"
}

# is_png FILE: FILE starts with the PNG signature.
is_png() { [ "$(od -An -tx1 -N8 "$1" | tr -d ' \n')" = 89504e470d0a1a0a ]; }
no_temporary() { if ls -a "$1" | grep -q '\.tmp-'; then fail "a temporary file was left behind in $1"; fi; }
scene=$data/scene_basic.json

case $case_name in
refused_scene)
  # Past the scene's triangle limit: refused before anything is built.
  expect_refusal "refused_scene.json: objects[0].mesh.sphere: expected at most 16777216 triangles" \
    "$work/out.png" "$raster" render "$data/refused_scene.json" -o "$work/out.png" ;;
missing_folder)
  expect_refusal "cannot write PNG: No such file or directory" \
    "$work/missing/out.png" "$raster" render "$data/scene_basic.json" -o "$work/missing/out.png" ;;
output_is_folder)
  mkdir "$work/out.png"
  "$raster" render "$data/scene_basic.json" -o "$work/out.png" 2>"$work/stderr"
  status=$?
  cat "$work/stderr"
  [ "$status" -eq 1 ] || fail "exit status $status, expected 1"
  grep -qF "out.png: cannot write PNG" "$work/stderr" || fail "no clear message"
  [ -d "$work/out.png" ] && [ -z "$(ls "$work/out.png")" ] || fail "the folder at the output path was changed"
  if ls "$work" | grep -q '\.tmp-'; then fail "a temporary file was left behind"; fi
  echo "ok: $case_name" ;;
memory_limit)
  # 16384 x 16384 needs 2 GiB; with 1 GiB of address space the renderer
  # refuses before allocating (not a std::bad_alloc, not the OOM killer).
  # One thread, so the figure does not depend on the machine's cores.
  expect_refusal "Renderer: a 16384x16384 image needs 2.03 GiB, more than" "$work/out.png" \
    sh -c 'ulimit -v 1048576 && exec "$0" render "$1" -o "$2" --threads 1' "$raster" "$data/huge_image.json" \
    "$work/out.png" ;;
full_disk)
  # A real full disk: a 8 KiB tmpfs in a private mount namespace (root and
  # unshare needed; skipped otherwise). The 64x48 image's PNG does not fit.
  mkdir "$work/disk"
  unshare -m sh -c 'mount -t tmpfs -o size=8k tmpfs "$0" 2>/dev/null || exit 77
    head -c 6000 /dev/zero > "$0/filler" || exit 77
    "$1" render "$2" -o "$0/out.png"; status=$?
    rm -f "$0/filler"
    [ -e "$0/out.png" ] && { echo "FAIL: out.png exists"; exit 1; }
    ls "$0" | grep -q "\.tmp-" && { echo "FAIL: a temporary file was left"; exit 1; }
    [ "$status" -eq 1 ] || { echo "FAIL: exit status $status"; exit 1; }
    exit 0' "$work/disk" "$raster" "$data/scene_basic.json" 2>"$work/stderr"
  status=$?
  cat "$work/stderr"
  [ "$status" -eq 77 ] && { echo "skipped: cannot mount a tmpfs here"; exit 77; }
  [ "$status" -eq 0 ] || fail "full disk case (status $status)"
  grep -qF "No space left on device" "$work/stderr" || fail "stderr does not say the disk is full"
  echo "ok: $case_name" ;;
char_device)
  # A node like /dev/null: written through, still a device afterwards.
  mknod "$work/null" c 1 3 2>/dev/null || { echo "skipped: mknod needs root"; exit 77; }
  "$raster" render "$scene" -o "$work/null" || fail "writing to a null device failed"
  [ -c "$work/null" ] || fail "the device node was replaced"
  no_temporary "$work"
  echo "ok: $case_name" ;;
full_device)
  # A node like /dev/full: every write fails with ENOSPC.
  mknod "$work/full" c 1 7 2>/dev/null || { echo "skipped: mknod needs root"; exit 77; }
  "$raster" render "$scene" -o "$work/full" 2>"$work/stderr"
  status=$?
  cat "$work/stderr"
  [ "$status" -eq 1 ] || fail "exit status $status, expected 1"
  grep -qF "$work/full: cannot write PNG: No space left on device" "$work/stderr" || fail "no clear message"
  [ -c "$work/full" ] || fail "the device node was replaced"
  no_temporary "$work"
  echo "ok: $case_name" ;;
fifo)
  mkfifo "$work/pipe"
  cat "$work/pipe" >"$work/received" &
  "$raster" render "$scene" -o "$work/pipe" || fail "writing to a FIFO failed"
  wait
  [ -p "$work/pipe" ] || fail "the FIFO was replaced"
  is_png "$work/received" || fail "the FIFO's reader got no PNG"
  "$raster" render "$scene" -o "$work/file.png" || fail "writing a file failed"
  cmp -s "$work/received" "$work/file.png" || fail "the FIFO's PNG differs from the file's"
  no_temporary "$work"
  echo "ok: $case_name" ;;
symlink)
  # Both links are followed and the files they name replaced; the links stay.
  mkdir "$work/real"
  echo old >"$work/real/image.png"
  ln -s real/image.png "$work/link.png"
  ln -s "$work/real/missing.png" "$work/dangling.png"
  "$raster" render "$scene" -o "$work/link.png" || fail "writing through a link failed"
  "$raster" render "$scene" -o "$work/dangling.png" || fail "writing through a dangling link failed"
  [ -L "$work/link.png" ] && [ -L "$work/dangling.png" ] || fail "a link was replaced"
  is_png "$work/real/image.png" || fail "the linked file was not replaced by the PNG"
  is_png "$work/real/missing.png" || fail "the dangling link's file was not made"
  no_temporary "$work"
  no_temporary "$work/real"
  echo "ok: $case_name" ;;
read_only_file)
  echo old >"$work/kept.png"
  chmod 0444 "$work/kept.png"
  "$raster" render "$scene" -o "$work/kept.png" || fail "replacing a read-only file failed"
  is_png "$work/kept.png" || fail "not replaced by the PNG"
  [ "$(stat -c %a "$work/kept.png")" = 444 ] || fail "mode $(stat -c %a "$work/kept.png"), expected 444"
  no_temporary "$work"
  echo "ok: $case_name" ;;
stdout)
  # `-o -`: the PNG on standard output, --stats on standard error; and
  # /dev/stdout into a pipe (written in place, not renamed over).
  "$raster" render "$scene" -o "$work/file.png" || fail "writing a file failed"
  "$raster" render "$scene" -o - --stats >"$work/stdout.png" 2>"$work/stderr" || fail "-o - failed"
  cmp -s "$work/stdout.png" "$work/file.png" || fail "-o - did not write the same PNG alone to stdout"
  grep -q "^triangles drawn" "$work/stderr" || fail "--stats with -o - is not on stderr"
  "$raster" render "$scene" -o /dev/stdout | cat >"$work/piped.png"
  cmp -s "$work/piped.png" "$work/file.png" || fail "-o /dev/stdout into a pipe did not write the PNG"
  echo "ok: $case_name" ;;
other_extension)
  "$raster" render "$scene" -o "$work/out.jpg" 2>"$work/stderr"
  status=$?
  cat "$work/stderr"
  [ "$status" -eq 2 ] || fail "exit status $status, expected 2"
  grep -qF "$work/out.jpg: cannot write PNG: the name ends in .jpg" "$work/stderr" || fail "no clear message"
  [ ! -e "$work/out.jpg" ] || fail "out.jpg was written"
  "$raster" render "$scene" -o "$work/upper.PNG" || fail ".PNG refused"
  echo "ok: $case_name" ;;
png_mode)
  # --png small: a valid PNG, smaller than the fast one; anything else refused.
  "$raster" render "$scene" -o "$work/fast.png" || fail "--png fast (default) failed"
  "$raster" render "$scene" -o "$work/small.png" --png small || fail "--png small failed"
  is_png "$work/small.png" || fail "--png small wrote no PNG"
  [ "$(stat -c %s "$work/small.png")" -lt "$(stat -c %s "$work/fast.png")" ] || fail "--png small is not smaller"
  "$raster" render "$scene" -o "$work/x.png" --png tiny 2>"$work/stderr"
  [ $? -eq 2 ] && grep -qF -- "--png expects fast or small, got 'tiny'" "$work/stderr" || fail "--png tiny not refused"
  echo "ok: $case_name" ;;
*) fail "unknown case $case_name" ;;
esac
