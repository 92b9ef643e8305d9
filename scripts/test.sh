#!/usr/bin/env bash
# Install what the tests need into .venv (the ROS 2 Jazzy wheels included), then run every
# package's tests, the real-graph ones too, and the linter.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh
# the deployment tests check the boat's udev rules and units with udevadm and systemd-analyze,
# the plan.html test renders the map in headless Chromium
missing=""
command -v udevadm >/dev/null || missing="$missing udev"
command -v chromium >/dev/null || missing="$missing chromium"
if [ -n "$missing" ] && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  echo "test.sh: installing$missing (Debian packages) for the tests" >&2
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing >/dev/null
fi
bash scripts/build_ros_interfaces.sh  # can_msgs, radar_msgs and tf2_msgs, which PyPI lacks, for the node tests
.venv/bin/python -m pytest src "$@"
.venv/bin/ruff check src bench
