#!/usr/bin/env bash
# Renders a pipeline report (report.html of `wingrock run`) in headless Chromium to a PNG and checks that
# the figures are present:
#   1. every <img> of the HTML is a PNG data URI whose decoded size is > 0 (and at least MIN_FIGURES of them),
#   2. the screenshot is not blank (more than one distinct pixel colour, counted with python3).
# Installs the Debian package chromium with apt-get when it is missing (as scripts/setup.sh does).
# Usage: scripts/report-screenshot.sh REPORT.html [OUT.png] [MIN_FIGURES]
# Exit 0 when both checks pass; 1 when a check fails; 2 for bad arguments or no chromium.
set -euo pipefail
html=${1:?usage: report-screenshot.sh REPORT.html [OUT.png] [MIN_FIGURES]}
out=${2:-${html%.html}.png}
min_figures=${3:-1}
[[ -f $html ]] || { echo "report-screenshot: $html not found" >&2; exit 2; }

browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z $browser ]]; then
  echo "report-screenshot: installing chromium (Debian package)"
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends chromium
  browser=$(command -v chromium || true)
fi
[[ -n $browser ]] || { echo "report-screenshot: chromium is not available" >&2; exit 2; }

# 1. the figures in the HTML
/usr/bin/python3 - "$html" "$min_figures" <<'PY'
import base64, re, sys
text = open(sys.argv[1], encoding="utf-8").read()
imgs = re.findall(r'<img[^>]*src="data:image/png;base64,([A-Za-z0-9+/=]*)"', text)
all_imgs = re.findall(r"<img", text)
sizes = [len(base64.b64decode(b)) for b in imgs]
ok = [s for s in sizes if s > 0]
print(f"report-screenshot: {len(all_imgs)} <img>, {len(ok)} PNG data URIs with decoded size > 0 "
      f"(bytes: {min(sizes) if sizes else 0} .. {max(sizes) if sizes else 0})")
if len(ok) != len(all_imgs) or len(ok) < int(sys.argv[2]):
    sys.exit("report-screenshot: FAILED: missing or empty figures")
PY

# 2. the screenshot (tall window: the whole report)
abs_html=$(readlink -f "$html")
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1100,6000 \
  --screenshot="$out" "file://$abs_html" > /dev/null 2>&1
[[ -s $out ]] || { echo "report-screenshot: FAILED: no screenshot written" >&2; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import sys
import matplotlib.image as mpimg
img = mpimg.imread(sys.argv[1])
flat = img.reshape(-1, img.shape[-1])
colours = len({tuple(p) for p in flat[:: max(1, len(flat) // 200000)]})
print(f"report-screenshot: {sys.argv[1]} {img.shape[1]}x{img.shape[0]}, {colours} distinct colours (sampled)")
if colours < 10:
    sys.exit("report-screenshot: FAILED: blank screenshot")
PY
echo "report-screenshot: OK"
