"""DragonFly 77 GHz radar driver: CAN target lists to LaserScan and RadarScan."""
