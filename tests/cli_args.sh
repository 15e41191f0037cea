#!/bin/sh
# The CLI's command line (README, "The CLI"): --help and -h after `render`,
# --opt=value for every option, --size WxH, `view` and its options, and the
# messages of refused values (usage errors: exit status 2, the option and the
# allowed range named).
#   cli_args.sh RASTER SOURCE_DIR CASE
. "$(dirname "$0")/cli_prelude.sh"

# run STATUS COMMAND...: runs it with stdout and stderr in $work, checks the status.
run() {
  expected=$1
  shift
  "$@" >"$work/stdout" 2>"$work/stderr"
  status=$?
  cat "$work/stdout" "$work/stderr"
  [ "$status" -eq "$expected" ] || fail "exit status $status, expected $expected"
}
has() { grep -qF -- "$2" "$work/$1" || fail "$1 does not contain '$2'"; }
# The width and height in a PNG's IHDR (bytes 16 to 23), as "W H".
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4, $5 * 16777216 + $6 * 65536 + $7 * 256 + $8 }'; }

case $case_name in
help)
  for flag in --help -h; do
    run 0 "$raster" render "$flag"
    has stdout "Usage:"
    run 0 "$raster" render "$data/scene_basic.json" -o "$work/out.png" "$flag"
    [ ! -e "$work/out.png" ] || fail "render $flag wrote an image"
  done ;;
equals)
  run 0 "$raster" render "$data/scene_basic.json" --output="$work/a.png" --threads=2 --frames=2 --isa=auto --stats
  has stdout "threads           2"
  has stdout "(2 frames, 64x48)"
  [ -s "$work/a.png" ] || fail "no image"
  run 2 "$raster" render "$data/scene_basic.json" -o "$work/b.png" --stats=yes
  has stderr "raster: --stats takes no value"
  run 2 "$raster" render "$data/scene_basic.json" -o "$work/b.png" --threads=
  has stderr "raster: --threads: expected a whole number from 1 to 256, got ''" ;;
size)
  run 0 "$raster" render "$data/scene_basic.json" -o "$work/a.png" --size 40x24 --stats
  has stdout "(1 frame, 40x24)"
  [ "$(png_size "$work/a.png")" = "40 24" ] || fail "the PNG is $(png_size "$work/a.png"), expected 40 24"
  run 0 "$raster" render "$data/scene_basic.json" -o "$work/b.png" --size=7x300
  [ "$(png_size "$work/b.png")" = "7 300" ] || fail "the PNG is $(png_size "$work/b.png"), expected 7 300"
  for bad in 0x10 10x16385 10 x10 10x 10x10x10 -4x10 ax4; do
    run 2 "$raster" render "$data/scene_basic.json" -o "$work/c.png" --size "$bad"
    has stderr "raster: --size: expected WIDTHxHEIGHT, each a whole number from 1 to 16384, got '$bad'"
  done
  [ ! -e "$work/c.png" ] || fail "a refused --size wrote an image" ;;
counts)
  for bad in 0 257 -1 2.5 1e3 99999999999999999999 ' 3'; do
    run 2 "$raster" render "$data/scene_basic.json" -o "$work/a.png" --threads "$bad"
    has stderr "raster: --threads: expected a whole number from 1 to 256, got '$bad'"
  done
  run 2 "$raster" render "$data/scene_basic.json" -o "$work/a.png" --frames=0
  has stderr "raster: --frames: expected a whole number from 1 to 1000000, got '0'"
  has stderr "Try 'raster --help'." ;;
view)
  bunny=$2/demos/models/bunny.obj
  run 0 "$raster" view "$bunny" -o "$work/a.png" --stats
  has stdout "(1 frame, 512x512)"
  [ "$(png_size "$work/a.png")" = "512 512" ] || fail "the PNG is $(png_size "$work/a.png"), expected 512 512"
  run 0 "$raster" view "$bunny" -o "$work/b.png" --size=96x64 --azimuth=-45.5 --elevation 60 --background 0,0.5,1 \
    --threads 1 --png small
  [ "$(png_size "$work/b.png")" = "96 64" ] || fail "the PNG is $(png_size "$work/b.png"), expected 96 64"
  # Another angle is another picture; the same options give the same bytes.
  run 0 "$raster" view "$bunny" -o "$work/c.png" --size=96x64 --azimuth=-45.5 --elevation 60 --background 0,0.5,1
  run 0 "$raster" view "$bunny" -o "$work/d.png" --size=96x64 --azimuth=45 --elevation 60 --background 0,0.5,1
  cmp -s "$work/b.png" "$work/c.png" && fail "--png small gave the same bytes as fast"
  cmp -s "$work/c.png" "$work/d.png" && fail "two azimuths gave the same picture"
  run 0 "$raster" view --help
  has stdout "raster view MODEL" ;;
outputs)
  # --depth and --camera-json beside the PNG: camera Z as .npy (read back by
  # its header and size) or .exr, and the camera file.
  run 0 "$raster" render "$data/scene_basic.json" -o "$work/a.png" --depth "$work/d.npy" --camera-json="$work/c.json"
  head -c 6 "$work/d.npy" | od -An -c | grep -q "N   U   M   P   Y" || fail "d.npy is not a .npy file"
  has c.json '"width": 64'
  has c.json '"camera_to_world"'
  [ "$(wc -c <"$work/d.npy")" -eq $((128 + 64 * 48 * 4)) ] || fail "d.npy is not 64 x 48 float32"
  run 0 "$raster" view "$2/demos/models/bunny.obj" -o "$work/b.png" --size 32x16 --depth "$work/d.EXR"
  head -c 4 "$work/d.EXR" | od -An -tx1 | grep -q "76 2f 31 01" || fail "d.EXR is not an OpenEXR file"
  run 0 "$raster" render "$data/scene_basic.json" -o "$work/g.png" --depth "$work/d.png" --depth-scale 5000
  [ "$(png_size "$work/d.png")" = "64 48" ] || fail "d.png is $(png_size "$work/d.png"), expected 64 48"
  [ "$(od -An -tu1 -j24 -N2 "$work/d.png" | tr -s ' ')" = " 16 0" ] || fail "d.png is not 16-bit grayscale"
  # The scale reaches the writer (it once did not: every PNG was in 1/1000s).
  run 0 "$raster" render "$data/scene_basic.json" -o "$work/g.png" --depth "$work/d1000.png" --depth-scale 1000
  ! cmp -s "$work/d.png" "$work/d1000.png" || fail "--depth-scale 5000 wrote the same depth PNG as 1000"
  run 2 "$raster" render "$data/scene_basic.json" -o "$work/e.png" --depth "$work/d.tiff"
  has stderr "raster: --depth $work/d.tiff: expected a name ending in .npy, .exr or .png"
  run 2 "$raster" render "$data/scene_basic.json" -o "$work/e.png" --depth "$work/d.png" --depth-scale 0
  has stderr "raster: --depth-scale: expected a number > 0"
  [ ! -e "$work/e.png" ] || fail "a refused --depth wrote an image"
  printf '{"format": 1}' >"$work/bad.json"
  run 1 "$raster" render "$work/bad.json" -o "$work/f.png" --depth "$work/f.npy" --camera-json "$work/f.json"
  [ ! -e "$work/f.png" ] && [ ! -e "$work/f.npy" ] && [ ! -e "$work/f.json" ] || fail "a refused scene wrote an output" ;;
samples)
  # --samples overrides render.samples; a transparent background makes the
  # PNG RGBA (color type 6, byte 25), an opaque one RGB (2).
  run 0 "$raster" render "$data/scene_basic.json" -o "$work/a.png" --samples 4 --stats
  has stdout "samples           4"
  [ "$(od -An -tu1 -j25 -N1 "$work/a.png" | tr -d ' ')" = "2" ] || fail "a.png is not RGB"
  run 0 "$raster" view "$2/demos/models/bunny.obj" -o "$work/b.png" --size 32x32 --samples=16 --stats
  has stdout "samples           16"
  for bad in 3 5 12; do
    run 2 "$raster" render "$data/scene_basic.json" -o "$work/c.png" --samples "$bad"
    has stderr "raster: --samples: expected 1, 2, 4, 8 or 16, got $bad"
  done
  for bad in 0 32; do
    run 2 "$raster" render "$data/scene_basic.json" -o "$work/c.png" --samples "$bad"
    has stderr "raster: --samples: expected a whole number from 1 to 16, got '$bad'"
  done
  [ ! -e "$work/c.png" ] || fail "a refused --samples wrote an image"
  sed -e 's/"format": 1/"format": 2/' -e 's/"height": 48/"height": 48, "background": [0, 0, 0, 0]/' \
    -e "s|\"quad.obj\"|\"$data/quad.obj\"|" "$data/scene_basic.json" >"$work/clear.json"
  run 0 "$raster" render "$work/clear.json" -o "$work/d.png" --samples 4
  [ "$(od -An -tu1 -j25 -N1 "$work/d.png" | tr -d ' ')" = "6" ] || fail "d.png is not RGBA"
  run 0 "$raster" view "$2/demos/models/bunny.obj" -o "$work/e.png" --size 32x32 --background 0,0,0,0.5
  [ "$(od -An -tu1 -j25 -N1 "$work/e.png" | tr -d ' ')" = "6" ] || fail "e.png is not RGBA"
  for bad in 0,0 0,0,0,0,0 0,0,0,2; do
    run 2 "$raster" view "$2/demos/models/bunny.obj" -o "$work/f.png" --background "$bad"
    has stderr "raster: --background: expected"
  done ;;
view_errors)
  bunny=$2/demos/models/bunny.obj
  run 2 "$raster" view -o "$work/a.png"
  has stderr "raster: view needs a model file"
  run 2 "$raster" view "$bunny" "$bunny" -o "$work/a.png"
  has stderr "raster: more than one model file given"
  run 2 "$raster" view "$bunny" -o "$work/a.png" --elevation 91
  has stderr "raster: --elevation: expected -90 to 90 degrees"
  for bad in x 1e99 nan ''; do
    run 2 "$raster" view "$bunny" -o "$work/a.png" --azimuth "$bad"
    has stderr "raster: --azimuth: expected a number, got '$bad'"
  done
  for bad in 1,2 1,1,1,1,1 a,b,c 0,0.5, 1,1,1,2; do
    run 2 "$raster" view "$bunny" -o "$work/a.png" --background "$bad"
    has stderr "raster: --background: expected"
  done
  run 2 "$raster" view "$bunny" -o "$work/a.jpg"
  has stderr "PNG is the only format written"
  run 1 "$raster" view "$work/missing.ply" -o "$work/a.png"
  has stderr "raster: $work/missing.ply: open: cannot read file"
  printf 'v 0 0 0\nf 1 2 3\n' >"$work/bad.obj"
  run 1 "$raster" view "$work/bad.obj" -o "$work/a.png"
  has stderr "raster: $work/bad.obj: line 2:"
  [ ! -e "$work/a.png" ] || fail "a refused view wrote an image" ;;
*)
  fail "unknown case $case_name" ;;
esac
echo "ok: $case_name"
