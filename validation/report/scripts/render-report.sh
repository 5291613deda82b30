#!/usr/bin/env bash
# Screenshots a report directory's index.html with headless Chromium, to
# check by eye that the page (tables, inline SVG charts) renders offline.
#
#   validation/report/scripts/render-report.sh DIR [OUT.png] [WIDTH,HEIGHT]
#
# OUT defaults to DIR/screenshot.png, the window to 1280,4000 (the PNG is
# cut at that height; pass a larger one for long reports). Network access
# is blocked (every host resolves to nothing), so anything that needs the
# network shows up as missing. Needs Chromium (Debian: apt-get install -y
# chromium). Tooling only: `cargo test` does not run it. Sample input:
#   cargo run -p latcon-report --example sample_report -- /tmp/sample
set -euo pipefail

dir=${1:?usage: render-report.sh DIR [OUT.png] [WIDTH,HEIGHT]}
[ -f "$dir/index.html" ] || { echo "no $dir/index.html" >&2; exit 2; }
out=$(realpath -m "${2:-$dir/screenshot.png}")
size=${3:-1280,4000}
page=$(realpath "$dir/index.html")

browser=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
[ -n "$browser" ] || { echo "Chromium not found (Debian: apt-get install -y chromium)" >&2; exit 2; }

profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT

"$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --host-resolver-rules="MAP * ~NOTFOUND" \
  --user-data-dir="$profile" --hide-scrollbars \
  --window-size="$size" --screenshot="$out" "file://$page" 2>"$profile/stderr" || {
  cat "$profile/stderr" >&2
  exit 1
}
[ -s "$out" ] || { cat "$profile/stderr" >&2; echo "no screenshot written" >&2; exit 1; }
echo "wrote $out"
