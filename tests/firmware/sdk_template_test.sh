#!/usr/bin/env bash
# The firmware SDK as a user sees it: copy firmware/examples/template to a temporary folder,
# configure it with nothing but the SDK's toolchain file, build it with the cross compiler and run
# it on gleanmer-vp with two frames of the room scenario; its console lines and exit code must
# show that it printed, read the config block and ran both frames by interrupt.
#   sdk_template_test.sh <template dir> <sdk dir> <gleanmer-vp>
set -euo pipefail
template=$(realpath "$1") sdk=$(realpath "$2") vp=$(realpath "$3")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$template" "$work/my_fw"
cmake -S "$work/my_fw" -B "$work/build" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$sdk/toolchain-rv32.cmake" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
test -f "$work/build/my_firmware.elf" || { echo "FAIL: no my_firmware.elf"; exit 1; }
rc=0
"$vp" run --elf "$work/build/my_firmware.elf" --scenario room --frames 2 --no-frame-cache \
  > "$work/out.log" 2> "$work/err.log" || rc=$?
cat "$work/out.log" "$work/err.log"
fail=0
expect() {
  grep -qF -- "$1" "$work/out.log" || { echo "FAIL: no line with '$1'"; fail=1; }
}
expect "[fw] hello from my firmware"
expect "[fw] config block: "
expect "[fw] frame 0: "
expect "[fw] frame 1: "
expect "[fw] done: 2 frames"
[ "$rc" -eq 0 ] || { echo "FAIL: exit code $rc, expected 0"; fail=1; }
# Without a frame source the config block stays empty: the template says so and exits 5.
rc=0
"$vp" run --elf "$work/build/my_firmware.elf" > "$work/out2.log" 2>&1 || rc=$?
grep -qF "no config block" "$work/out2.log" || { echo "FAIL: no 'no config block' line"; fail=1; }
[ "$rc" -eq 5 ] || { echo "FAIL: exit code $rc without a frame source, expected 5"; fail=1; }
exit $fail
