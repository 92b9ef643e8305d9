#!/usr/bin/env bash
# Install the Jetyak's deployment: udev rules (stable device names), CAN bring-up at boot
# (systemd-networkd for a socketcan adapter, or slcand for an SLCAN one), the systemd unit that
# starts the whole-boat launch as an unprivileged user, its environment file and jetyak-env.
#
#   sudo bash scripts/install_jetyak.sh [--dry-run] [--prefix DIR] [--user NAME] [--workspace DIR]
#        [--can socketcan|slcan] [--bitrate BIT/S] [--domain-id N]
#        [--gps-usb VID:PID] [--gps-serial SERIAL] [--slcan-usb VID:PID] [--slcan-serial SERIAL]
#
# --dry-run lists every file it would write and every command it would run, and does nothing.
# --prefix DIR installs under DIR instead of / (for packaging and tests); then no user is
# created and no udevadm/systemctl command is run. The environment file is kept if it exists.
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
DEPLOY=$ROOT/src/lakecover_bringup/deploy
DRY_RUN=0
PREFIX=/
BOAT_USER=jetyak
WORKSPACE=$ROOT
CAN=socketcan
BITRATE=500000
DOMAIN_ID=42
GPS_USB=1a86:7523     # CH340, the WIT USB units' adapter
GPS_SERIAL=
SLCAN_USB=16d0:117e   # CANable (slcan firmware)
SLCAN_SERIAL=
SLCAN_TTY_BAUD=115200
ENV_FILE=/etc/jetyak/jetyak.env

die() { echo "install_jetyak.sh: error: $*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case $1 in
    --dry-run) DRY_RUN=1 ;;
    --prefix) PREFIX=${2:?--prefix needs a directory}; shift ;;
    --user) BOAT_USER=${2:?--user needs a name}; shift ;;
    --workspace) WORKSPACE=${2:?--workspace needs a directory}; shift ;;
    --can) CAN=${2:?--can needs socketcan or slcan}; shift ;;
    --bitrate) BITRATE=${2:?--bitrate needs bit/s}; shift ;;
    --domain-id) DOMAIN_ID=${2:?--domain-id needs a number}; shift ;;
    --gps-usb) GPS_USB=${2:?--gps-usb needs VID:PID}; shift ;;
    --gps-serial) GPS_SERIAL=${2:?--gps-serial needs a serial number}; shift ;;
    --slcan-usb) SLCAN_USB=${2:?--slcan-usb needs VID:PID}; shift ;;
    --slcan-serial) SLCAN_SERIAL=${2:?--slcan-serial needs a serial number}; shift ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option $1 (see --help)" ;;
  esac
  shift
done

case $CAN in socketcan|slcan) ;; *) die "--can must be socketcan or slcan, not $CAN" ;; esac
[[ $DOMAIN_ID =~ ^[0-9]+$ ]] && [ "$DOMAIN_ID" -le 232 ] || die "--domain-id must be 0..232, not $DOMAIN_ID"
[[ $GPS_USB =~ ^[0-9a-f]{4}:[0-9a-f]{4}$ ]] || die "--gps-usb must be VID:PID in lower-case hex, not $GPS_USB"
[[ $SLCAN_USB =~ ^[0-9a-f]{4}:[0-9a-f]{4}$ ]] || die "--slcan-usb must be VID:PID in lower-case hex, not $SLCAN_USB"
case $WORKSPACE in *"|"*|*"&"*) die "--workspace must not contain | or &" ;; esac
[[ $BOAT_USER =~ ^[a-z_][a-z0-9_-]*$ ]] || die "--user must be a plain user name, not $BOAT_USER"
# slcand -sN: the CAN bit rates an SLCAN adapter knows
declare -A SLCAN_SPEEDS=([10000]=0 [20000]=1 [50000]=2 [100000]=3 [125000]=4 [250000]=5 [500000]=6 [800000]=7 [1000000]=8)
SLCAN_SPEED=${SLCAN_SPEEDS[$BITRATE]:-}
[ -n "$SLCAN_SPEED" ] || die "--bitrate must be one of 10000 20000 50000 100000 125000 250000 500000 800000 1000000"

serial_match() { [ -n "$1" ] && printf 'ATTRS{serial}=="%s", ' "$1" || true; }

render() {  # template → stdout with every @NAME@ filled in
  sed -e "s|@USER@|$BOAT_USER|g" -e "s|@WORKSPACE@|$WORKSPACE|g" -e "s|@ENV_FILE@|$ENV_FILE|g" \
      -e "s|@BITRATE@|$BITRATE|g" -e "s|@SLCAN_SPEED@|$SLCAN_SPEED|g" -e "s|@SLCAN_TTY_BAUD@|$SLCAN_TTY_BAUD|g" \
      -e "s|@DOMAIN_ID@|$DOMAIN_ID|g" \
      -e "s|@GPS_VENDOR@|${GPS_USB%%:*}|g" -e "s|@GPS_PRODUCT@|${GPS_USB##*:}|g" \
      -e "s|@GPS_SERIAL_MATCH@|$(serial_match "$GPS_SERIAL")|g" \
      -e "s|@SLCAN_VENDOR@|${SLCAN_USB%%:*}|g" -e "s|@SLCAN_PRODUCT@|${SLCAN_USB##*:}|g" \
      -e "s|@SLCAN_SERIAL_MATCH@|$(serial_match "$SLCAN_SERIAL")|g" "$1"
}

target() { echo "${PREFIX%/}$1"; }

install_file() {  # template, final path, mode [keep]: write the rendered template under the prefix
  local src=$1 dest; dest=$(target "$2")
  if [ "${4:-}" = keep ] && [ -e "$dest" ]; then
    echo "keep  $dest (exists)"
    return
  fi
  echo "write $dest"
  if [ "$DRY_RUN" = 0 ]; then
    mkdir -p "$(dirname "$dest")"
    render "$src" > "$dest.tmp"
    chmod "$3" "$dest.tmp"
    mv "$dest.tmp" "$dest"
  fi
}

run() {  # a system command: only on the real root, never in a dry run
  if [ "$PREFIX" != / ]; then
    echo "skip  $* (--prefix $PREFIX)"
  elif [ "$DRY_RUN" = 1 ]; then
    echo "run   $*"
  else
    echo "run   $*"
    "$@"
  fi
}

install_file "$DEPLOY/udev/99-jetyak.rules" /etc/udev/rules.d/99-jetyak.rules 0644
install_file "$DEPLOY/systemd/jetyak.service" /etc/systemd/system/jetyak.service 0644
install_file "$DEPLOY/jetyak-env" /usr/local/bin/jetyak-env 0755
install_file "$DEPLOY/jetyak.env" "$ENV_FILE" 0644 keep
if [ "$CAN" = socketcan ]; then
  install_file "$DEPLOY/network/80-jetyak-can0.network" /etc/systemd/network/80-jetyak-can0.network 0644
else
  install_file "$DEPLOY/systemd/jetyak-slcand.service" /etc/systemd/system/jetyak-slcand.service 0644
fi

if [ "$PREFIX" = / ] && [ "$DRY_RUN" = 0 ] && [ "$CAN" = slcan ] && [ ! -x /usr/bin/slcand ]; then
  echo "install_jetyak.sh: warning: /usr/bin/slcand is missing: sudo apt-get install can-utils" >&2
fi
if [ "$PREFIX" != / ] || ! id -u "$BOAT_USER" >/dev/null 2>&1; then
  run useradd --create-home --user-group --groups dialout,plugdev "$BOAT_USER"
else
  run usermod --append --groups dialout,plugdev "$BOAT_USER"
fi
run udevadm control --reload-rules
run udevadm trigger --subsystem-match=tty --subsystem-match=usb
run systemctl daemon-reload
if [ "$CAN" = socketcan ]; then
  run systemctl enable systemd-networkd.service
else
  run systemctl enable jetyak-slcand.service
fi
run systemctl enable jetyak.service
