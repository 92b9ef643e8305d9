"""Write the monitor's scenario input bags into bags/monitor_<scenario>/ (for ros2 bag play).

python src/obstacle_monitor/scripts/make_scenario_bags.py
"""

import shutil
from pathlib import Path

from obstacle_monitor.simulate import SCENARIOS, write_scenario

if __name__ == '__main__':
    bags = Path(__file__).resolve().parents[3] / 'bags'
    for name in SCENARIOS:
        target = bags / f'monitor_{name}'
        shutil.rmtree(target, ignore_errors=True)
        print(write_scenario(name, target))
