#!/usr/bin/env bash
# Screenshot of the Rerun viewer showing a recording, on a machine with no GPU
# and no display: the recording is compacted (`rerun rrd optimize`: our
# streams are many small chunks, which the viewer loads slowly), served with
# Rerun's web viewer, opened in Chromium (SwiftShader WebGL) on Xvfb, and
# the screen is grabbed. The native viewer renders black frames under Xvfb
# with lavapipe, which is why this goes through the web viewer.
#
#   scripts/viewer-screenshot.sh RUN.rrd OUT.png [SECONDS_TO_LOAD]
#
# Needs: rerun-sdk==0.36.3 (pip), chromium, xvfb, imagemagick (apt).
set -euo pipefail
rrd=$1
out=$2
wait_s=${3:-60}
work=$(mktemp -d)
cleanup() {
  kill "${viewer_pid:-}" "${browser_pid:-}" "${xvfb_pid:-}" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
rerun rrd optimize "$rrd" > "$work/run.rrd"
rerun --serve-web --web-viewer-port 9090 --port 9876 "$work/run.rrd" > "$work/viewer.log" 2>&1 &
viewer_pid=$!
Xvfb :77 -screen 0 1600x1000x24 > "$work/xvfb.log" 2>&1 &
xvfb_pid=$!
sleep 5
DISPLAY=:77 chromium --no-sandbox --test-type --no-first-run \
  --use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader --ignore-gpu-blocklist \
  --window-position=0,0 --window-size=1600,1000 --user-data-dir="$work/profile" \
  --app="http://127.0.0.1:9090/?url=rerun%2Bhttp%3A%2F%2Flocalhost%3A9876%2Fproxy" \
  > "$work/browser.log" 2>&1 &
browser_pid=$!
sleep "$wait_s"
DISPLAY=:77 import -window root "$out.tmp.png"
mv "$out.tmp.png" "$out"
echo "wrote $out"
