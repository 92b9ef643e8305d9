# rosdep keys for dependencies that Ubuntu 24.04 does not package (installed with pip), and
# for rasterio and shapely in case the rosdistro database lacks them. See README "Building and running".
python3-rosbags-pip:
  ubuntu:
    pip:
      packages: [rosbags]
python3-mcap-pip:
  ubuntu:
    pip:
      packages: [mcap]
python3-python-tsp-pip:
  ubuntu:
    pip:
      packages: [python-tsp]
python3-fast-tsp-pip:
  ubuntu:
    pip:
      packages: [fast-tsp]
python3-rasterio:
  ubuntu: [python3-rasterio]
python3-shapely:
  ubuntu: [python3-shapely]
