"""Deployment: the install script's dry run lists exactly what it writes, the units pass
``systemd-analyze verify``, the udev rules parse, and the files agree with config/jetyak.yaml."""

import configparser
import os
import re
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest

from lakecover_bringup.core.boat import FOLLOW_REMAINING, remappings
from lakecover_common.params import load_ros_params

ROOT = Path(__file__).resolve().parents[3]
SCRIPT = ROOT / 'scripts/install_jetyak.sh'
JETYAK = ROOT / 'config/jetyak.yaml'
SYSTEM_UNITS = Path('/usr/lib/systemd/system')
RULES = '/etc/udev/rules.d/99-jetyak.rules'


def install(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(['bash', str(SCRIPT), *args], capture_output=True, text=True, timeout=60)


def written(out: str) -> list[str]:
    return [line.split(' ', 1)[1] for line in out.splitlines() if line.startswith('write ')]


@pytest.fixture(scope='module', params=['socketcan', 'slcan'])
def installed(request, tmp_path_factory):
    """A real install under a temporary prefix, with the dry run's listing."""
    prefix = tmp_path_factory.mktemp(f'root_{request.param}')
    args = ('--prefix', str(prefix), '--can', request.param, '--gps-serial', 'WT123', '--workspace', '/home/j/ws')
    dry = install('--dry-run', *args)
    assert dry.returncode == 0, dry.stderr
    assert list(prefix.iterdir()) == []  # a dry run writes nothing
    real = install(*args)
    assert real.returncode == 0, real.stderr
    return request.param, prefix, dry.stdout, real.stdout


def test_dry_run_lists_exactly_what_is_written(installed):
    can, prefix, dry, real = installed
    files = sorted(str(p) for p in prefix.rglob('*') if p.is_file())
    assert sorted(written(dry)) == files == sorted(written(real))
    assert dry == real  # same lines: nothing is run under a prefix, only listed
    expected = [
        '/etc/udev/rules.d/99-jetyak.rules',
        '/etc/systemd/system/jetyak.service',
        '/usr/local/bin/jetyak-env',
        '/etc/jetyak/jetyak.env',
        '/etc/systemd/network/80-jetyak-can0.network'
        if can == 'socketcan'
        else '/etc/systemd/system/jetyak-slcand.service',
    ]
    assert written(dry) == [f'{prefix}{p}' for p in expected]
    assert not [line for line in dry.splitlines() if '@' in line]
    for path in files:  # every template placeholder filled in
        assert not re.search(r'@[A-Z_]+@', Path(path).read_text()), path


def test_dry_run_on_the_real_root_lists_the_system_commands():
    out = install('--dry-run', '--can', 'slcan')
    assert out.returncode == 0, out.stderr
    runs = [line[6:] for line in out.stdout.splitlines() if line.startswith('run   ')]
    assert runs[1:] == [
        'udevadm control --reload-rules',
        'udevadm trigger --subsystem-match=tty --subsystem-match=usb',
        'systemctl daemon-reload',
        'systemctl enable jetyak-slcand.service',
        'systemctl enable jetyak.service',
    ]
    assert runs[0].startswith(('useradd ', 'usermod ')) and runs[0].endswith(' jetyak')


def test_the_env_file_is_kept_on_reinstall(tmp_path):
    assert install('--prefix', str(tmp_path)).returncode == 0
    env = tmp_path / 'etc/jetyak/jetyak.env'
    env.write_text('ROS_DOMAIN_ID=7\n')
    again = install('--prefix', str(tmp_path), '--domain-id', '9')
    assert f'keep  {env} (exists)' in again.stdout and env.read_text() == 'ROS_DOMAIN_ID=7\n'


@pytest.mark.parametrize(
    'args, why',
    [
        (['--can', 'usb'], '--can must be socketcan or slcan'),
        (['--bitrate', '333333'], '--bitrate must be one of'),
        (['--gps-usb', '1A86-7523'], '--gps-usb must be VID:PID'),
        (['--bogus'], 'unknown option --bogus'),
    ],
)
def test_bad_options_are_one_line_and_exit_2(tmp_path, args, why):
    out = install('--prefix', str(tmp_path), *args)
    assert out.returncode == 2 and why in out.stderr and len(out.stderr.splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def unit_root(prefix: Path, tmp_path: Path) -> Path:
    """A --root for systemd-analyze: the installed files, the system's units, and stand-ins for
    the executables the units name that this machine lacks (slcand, ip)."""
    root = tmp_path / 'root'
    shutil.copytree(prefix, root)
    shutil.copytree(SYSTEM_UNITS, root / SYSTEM_UNITS.relative_to('/'), symlinks=True)
    for unit in (root / 'etc/systemd/system').glob('*.service'):
        for line in unit.read_text().splitlines():
            if line.startswith('Exec'):
                exe = root / shlex.split(line.split('=', 1)[1])[0].lstrip('-@+!').lstrip('/')
                if not exe.exists():
                    exe.parent.mkdir(parents=True, exist_ok=True)
                    exe.write_text('#!/bin/sh\n')
                    exe.chmod(0o755)
    return root


@pytest.mark.skipif(shutil.which('systemd-analyze') is None, reason='systemd-analyze missing (apt-get install systemd)')
def test_units_pass_systemd_analyze_verify(installed, tmp_path):
    _can, prefix, _dry, _real = installed
    root = unit_root(prefix, tmp_path)
    units = sorted(p.name for p in (root / 'etc/systemd/system').glob('*.service'))
    out = subprocess.run(
        ['systemd-analyze', 'verify', f'--root={root}', *units], capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0 and out.stdout == '' and out.stderr == '', out.stderr
    # the check can fail: an unknown key is reported
    bad = root / 'etc/systemd/system/jetyak.service'
    bad.write_text(bad.read_text().replace('Restart=on-failure', 'Restart=on-failure\nRestartt=always'))
    out = subprocess.run(
        ['systemd-analyze', 'verify', f'--root={root}', 'jetyak.service'], capture_output=True, text=True
    )
    assert "Unknown key 'Restartt'" in out.stderr


def test_units_restart_the_launch_as_the_boat_user_with_the_ros_environment(installed):
    _can, prefix, _dry, _real = installed
    unit = configparser.ConfigParser(strict=True, interpolation=None)
    unit.optionxform = str
    unit.read_string((prefix / 'etc/systemd/system/jetyak.service').read_text())
    svc = unit['Service']
    assert svc['User'] == 'jetyak' and svc['Restart'] == 'on-failure' and svc['StandardOutput'] == 'journal'
    assert svc['ExecStart'] == '/usr/local/bin/jetyak-env'
    env = dict(
        line.split('=', 1) for line in (prefix / 'etc/jetyak/jetyak.env').read_text().splitlines() if '=' in line
    )
    assert env['ROS_DOMAIN_ID'] == '42' and env['RMW_IMPLEMENTATION'] == 'rmw_fastrtps_cpp'
    assert env['JETYAK_WORKSPACE'] == '/home/j/ws' and env['GPS_PORT'] == '/dev/jetyak/gps'
    launcher = (prefix / 'usr/local/bin/jetyak-env').read_text()
    assert os.access(prefix / 'usr/local/bin/jetyak-env', os.X_OK)
    assert 'source "${JETYAK_ENV_FILE:-/etc/jetyak/jetyak.env}"' in launcher
    assert 'ros2 launch lakecover_bringup jetyak.launch.py' in launcher
    syntax = subprocess.run(['bash', '-n', str(prefix / 'usr/local/bin/jetyak-env')], capture_output=True, text=True)
    assert syntax.returncode == 0, syntax.stderr


def test_jetyak_env_starts_the_launch_with_the_device_arguments(installed, tmp_path):
    """jetyak-env run against stand-ins for ROS's setup files and ros2: the command it execs."""
    _can, prefix, _dry, _real = installed
    ws = tmp_path / 'ws'
    (ws / 'install').mkdir(parents=True)
    (ws / 'install/setup.bash').write_text('export PATH="%s:$PATH"\n' % (tmp_path / 'bin'))
    (tmp_path / 'bin').mkdir()
    (tmp_path / 'bin/ros2').write_text('#!/bin/sh\necho "ros2 $* domain=$ROS_DOMAIN_ID"\n')
    (tmp_path / 'bin/ros2').chmod(0o755)
    ros = tmp_path / 'opt/ros/fake'
    ros.mkdir(parents=True)
    (ros / 'setup.bash').write_text('')
    env_file = tmp_path / 'jetyak.env'
    text = (prefix / 'etc/jetyak/jetyak.env').read_text().replace('/home/j/ws', str(ws))
    env_file.write_text(text.replace('CAN_CHANNEL=can0', 'CAN_CHANNEL='))
    script = (prefix / 'usr/local/bin/jetyak-env').read_text().replace('/opt/ros/', f'{tmp_path}/opt/ros/')
    (tmp_path / 'jetyak-env').write_text(script)
    env = {'PATH': os.environ['PATH'], 'JETYAK_ENV_FILE': str(env_file), 'JETYAK_ROS_DISTRO': 'fake'}
    out = subprocess.run(['bash', str(tmp_path / 'jetyak-env')], capture_output=True, text=True, env=env, timeout=30)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == (
        'ros2 launch lakecover_bringup jetyak.launch.py gps_port:=/dev/jetyak/gps can_interface:=socketcan domain=42'
    )
    # FOLLOW_REMAINING (empty above: the launch's default) is passed as the launch argument
    assert 'FOLLOW_REMAINING=\n' in text
    env_file.write_text(text.replace('FOLLOW_REMAINING=\n', 'FOLLOW_REMAINING=true\n'))
    out = subprocess.run(['bash', str(tmp_path / 'jetyak-env')], capture_output=True, text=True, env=env, timeout=30)
    assert out.returncode == 0, out.stderr
    argument = out.stdout.split()[-2]
    assert argument == f'{FOLLOW_REMAINING.name}:=true' and remappings(FOLLOW_REMAINING.node, 'true')


def test_network_file_brings_up_can0_at_the_radar_bit_rate(tmp_path):
    """systemd-analyze does not read .network files: parsed here against systemd.network(5)."""
    assert install('--prefix', str(tmp_path)).returncode == 0
    net = configparser.ConfigParser(strict=True, interpolation=None)
    net.optionxform = str
    net.read_string((tmp_path / 'etc/systemd/network/80-jetyak-can0.network').read_text())
    assert {s: dict(net[s]) for s in net.sections()} == {
        'Match': {'Name': 'can0'},
        'CAN': {'BitRate': '500000', 'RestartSec': '100ms'},
    }
    radar = load_ros_params(JETYAK, 'dragonfly_radar_driver')
    assert int(net['CAN']['BitRate']) == radar['bitrate']
    assert (radar['interface'], radar['channel']) == ('socketcan', 'can0')


# udev rules: KEY[{attr}] OP "value", comma-separated (udev(7))
MATCH_KEYS = {'ACTION', 'SUBSYSTEM', 'KERNEL', 'ATTR', 'ATTRS', 'ENV', 'DRIVERS', 'SUBSYSTEMS', 'TAG'}
ASSIGN_KEYS = {'SYMLINK', 'GROUP', 'MODE', 'OWNER', 'TAG', 'ENV', 'RUN', 'NAME'}
ITEM = re.compile(r'([A-Z_]+)(\{[^}]+\})?(==|!=|\+=|-=|:=|=)"([^"]*)"')


def rule_items(text: str) -> list[list[tuple[str, str, str, str]]]:
    rules = []
    for line in text.splitlines():
        if not line.strip() or line.lstrip().startswith('#'):
            continue
        parts = [p.strip() for p in line.split(', ')]
        items = []
        for part in parts:
            m = ITEM.fullmatch(part)
            assert m, f'cannot parse {part!r} in {line!r}'
            key, attr, op, value = m.groups()
            assert key in (MATCH_KEYS if op in ('==', '!=') else ASSIGN_KEYS), f'{key}{op} in {line!r}'
            items.append((key, attr or '', op, value))
        rules.append(items)
    return rules


def test_udev_rules_name_the_devices_by_vendor_product_and_serial(tmp_path):
    assert install('--prefix', str(tmp_path), '--gps-serial', 'WT123').returncode == 0
    rules = rule_items((tmp_path / RULES.lstrip('/')).read_text())
    symlinks = {
        v: {(k, a, val) for k, a, op, val in r if op == '=='} for r in rules for k, _a, op, v in r if k == 'SYMLINK'
    }
    assert symlinks['jetyak/gps'] == {
        ('SUBSYSTEM', '', 'tty'),
        ('ATTRS', '{idVendor}', '1a86'),
        ('ATTRS', '{idProduct}', '7523'),
        ('ATTRS', '{serial}', 'WT123'),
    }
    assert ('ATTRS', '{idVendor}', '16d0') in symlinks['jetyak/slcan']
    assert ('ATTR', '{idVendor}', '0471') in symlinks['jetyak/usbcan']
    assert ('ATTR', '{idProduct}', '1200') in symlinks['jetyak/usbcan']
    # the parameters point at those names
    assert load_ros_params(JETYAK, 'wit_gps_driver')['port'] == '/dev/jetyak/gps'
    # without a serial the rule matches vendor and product only
    assert install('--prefix', str(tmp_path / 'b')).returncode == 0
    plain = rule_items((tmp_path / 'b' / RULES.lstrip('/')).read_text())
    assert not any(a == '{serial}' for r in plain for _k, a, _op, _v in r)


def udevadm_test(rules_dir: Path) -> str:
    """udevadm test's output with ``rules_dir`` mounted over /etc/udev/rules.d in a private mount
    namespace (the machine's own rules are untouched)."""
    script = (
        f'mount --bind {shlex.quote(str(rules_dir))} /etc/udev/rules.d && udevadm test --action=add /sys/class/net/lo'
    )
    out = subprocess.run(['unshare', '-m', 'sh', '-c', script], capture_output=True, text=True, timeout=60)
    return out.stdout + out.stderr


@pytest.mark.skipif(
    shutil.which('udevadm') is None or shutil.which('unshare') is None or os.geteuid() != 0,
    reason='needs udevadm (apt-get install -y udev) and root for a private mount namespace',
)
def test_udev_rules_parse_with_udevadm(tmp_path):
    assert install('--prefix', str(tmp_path / 'p'), '--gps-serial', 'WT123').returncode == 0
    rules = tmp_path / 'rules'
    rules.mkdir()
    shutil.copy(tmp_path / 'p' / RULES.lstrip('/'), rules / '99-jetyak.rules')
    (rules / '98-broken.rules').write_text('SUBSYSTEM=="tty", ATTRS{idVendor}="1a86", SYMLINK+="x"\n')
    out = udevadm_test(rules)
    assert 'Reading rules file: /etc/udev/rules.d/99-jetyak.rules' in out, out
    assert '/etc/udev/rules.d/98-broken.rules:1 Invalid operator for ATTRS' in out  # errors are reported
    assert '/etc/udev/rules.d/99-jetyak.rules:' not in out, out  # ... and ours has none
