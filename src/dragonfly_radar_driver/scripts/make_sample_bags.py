"""Regenerate bags/dragonfly_sample.log (simulated candump -L log) and its expected decoded bag.

python src/dragonfly_radar_driver/scripts/make_sample_bags.py
"""

import shutil
from pathlib import Path

from dragonfly_radar_driver.cli import main
from dragonfly_radar_driver.simulate import candump_lines

if __name__ == '__main__':
    bags = Path(__file__).resolve().parents[3] / 'bags'
    log = bags / 'dragonfly_sample.log'
    log.write_text('\n'.join(candump_lines()) + '\n')
    expected = bags / 'dragonfly_sample_expected'
    shutil.rmtree(expected, ignore_errors=True)
    main([str(log), '--out', str(expected)])
    print(log, expected)
