"""Regenerate bags/wit_gps_sample.bin (simulated capture) and its expected decoded bag.

python src/wit_gps_driver/scripts/make_sample_bags.py
"""

import shutil
from pathlib import Path

from wit_gps_driver.cli import main
from wit_gps_driver.simulate import drive_capture

if __name__ == '__main__':
    bags = Path(__file__).resolve().parents[3] / 'bags'
    capture = bags / 'wit_gps_sample.bin'
    capture.write_bytes(drive_capture())
    expected = bags / 'wit_gps_sample_expected'
    shutil.rmtree(expected, ignore_errors=True)
    main([str(capture), '--out', str(expected), '--start-time', '1780322400'])
    print(capture, expected)
