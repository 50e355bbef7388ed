#!/usr/bin/env bash
# Runs the report's headless-Chromium test, installing Chromium from Debian's
# packages when it is missing (root, as on CI). Absence is a failure here.
set -euo pipefail
if ! command -v chromium >/dev/null 2>&1; then
  apt-get update
  apt-get install -y chromium
fi
AAG_REQUIRE_CHROMIUM=1 cargo test --test integration report::html_report_loads_every_image_in_headless_chromium -- --nocapture
