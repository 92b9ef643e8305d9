"""Rewrite bags/drive_sample/ (the simulated station drive), bags/drive_sample_expected/ (its
replay) and bags/drive_sample_lines/ (the same drive in lines mode).

python src/lakecover_sim/scripts/make_drive_bags.py
"""

import shutil
from pathlib import Path

from lakecover_sim.core.scenario import DRIVE_PARAMS, DRIVES
from lakecover_sim.record import write_drive_bag
from lakecover_sim.replay import node_params, replay_bag
from lakecover_sim.run import simulate

if __name__ == '__main__':
    bags = Path(__file__).resolve().parents[3] / 'bags'
    drive_bag, expected, lines_bag = bags / 'drive_sample', bags / 'drive_sample_expected', bags / 'drive_sample_lines'
    for target in (drive_bag, expected, lines_bag):
        shutil.rmtree(target, ignore_errors=True)
    print(write_drive_bag(simulate(DRIVES['stations']), drive_bag, compress=True))
    replay_bag(drive_bag, expected, node_params(DRIVE_PARAMS), compress=True)
    print(expected)
    print(write_drive_bag(simulate(DRIVES['lines']), lines_bag, compress=True))
