# catkin_python_setup(): the quadruped_gait Python package (trial driver helper).
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["quadruped_gait"], package_dir={"": "src"}))
